// ReceiveRing and the emergency parser's test for M112.
#include "virtual_printer/serial_lines.hpp"

#include <cctype>

namespace nps::virtual_printer {

namespace {
bool is_end_of_line(char c) { return c == '\n' || c == '\r'; }
}  // namespace

bool ReceiveRing::push(char byte) {
  if (skipping_cut_line_) {
    // Not stored, so it takes no room; the cut line ends here.
    if (is_end_of_line(byte)) skipping_cut_line_ = false;
    return true;
  }
  if (bytes_.size() >= capacity_) return false;
  bytes_.push_back(byte);
  if (is_end_of_line(byte)) ++complete_lines_;
  return true;
}

std::optional<std::string> ReceiveRing::take_line() {
  while (complete_lines_ > 0) {
    std::string line;
    while (!is_end_of_line(bytes_.front())) {
      line.push_back(bytes_.front());
      bytes_.pop_front();
    }
    bytes_.pop_front();
    --complete_lines_;
    if (!line.empty()) return line;
  }
  return std::nullopt;
}

std::size_t ReceiveRing::flush() {
  const std::size_t dropped = bytes_.size();
  const bool cut = !bytes_.empty() && !is_end_of_line(bytes_.back());
  bytes_.clear();
  complete_lines_ = 0;
  if (cut) skipping_cut_line_ = true;
  return dropped;
}

void ReceiveRing::drop_partial_line() {
  while (!bytes_.empty() && !is_end_of_line(bytes_.back())) bytes_.pop_back();
  skipping_cut_line_ = false;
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
