// Small text helpers shared by the line-based parsers (printer replies, G-code positions).
#pragma once

#include <cctype>
#include <string_view>

namespace nps {

// 'text' without the white space (std::isspace) at either end.
inline std::string_view trim_space(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return text;
}

}  // namespace nps
