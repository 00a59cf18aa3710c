// LineSplitter and the emergency parser's test for M112.
#include "virtual_printer/serial_lines.hpp"

#include <cctype>

namespace nps::virtual_printer {

std::vector<std::string> LineSplitter::feed(std::string_view bytes) {
  std::vector<std::string> lines;
  for (const char c : bytes) {
    if (c == '\n' || c == '\r') {
      if (!partial_.empty()) lines.push_back(std::move(partial_));
      partial_.clear();
    } else {
      partial_.push_back(c);
    }
  }
  return lines;
}

bool is_emergency_stop(std::string_view line) {
  std::size_t i = 0;
  auto skip_spaces = [&] {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  };
  skip_spaces();
  // An optional line number in front: N<digits>.
  if (i < line.size() && (line[i] == 'N' || line[i] == 'n')) {
    ++i;
    while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i]))) ++i;
    skip_spaces();
  }
  if (line.size() - i < 4) return false;
  if ((line[i] != 'M' && line[i] != 'm') || line.substr(i + 1, 3) != "112") return false;
  i += 4;
  // M112 must end there (M1120 is another command).
  return i == line.size() || line[i] == ' ' || line[i] == '\t' || line[i] == '*' || line[i] == ';';
}

}  // namespace nps::virtual_printer
