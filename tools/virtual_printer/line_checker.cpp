// LineChecker: numbered lines must carry the next number and a correct XOR checksum.
#include "virtual_printer/line_checker.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>

namespace nps::virtual_printer {

namespace {

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

// The command without its ';' comment, trimmed.
std::string without_comment(std::string_view text) {
  const auto semicolon = text.find(';');
  return std::string(trim(text.substr(0, semicolon)));
}

std::uint8_t xor_of(std::string_view bytes) {
  std::uint8_t sum = 0;
  for (const char c : bytes) sum ^= static_cast<std::uint8_t>(c);
  return sum;
}

// The decimal number after '*' (up to a space or comment), or nothing if it is not one.
std::optional<unsigned> parse_checksum(std::string_view text) {
  text = trim(text.substr(0, text.find(';')));
  if (text.empty() || text.size() > 3) return std::nullopt;
  unsigned value = 0;
  for (const char c : text) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    value = value * 10 + static_cast<unsigned>(c - '0');
  }
  return value;
}

// The value of the N parameter of an M110 command, if it has one.
std::optional<std::int64_t> m110_target(const std::string& command) {
  for (std::size_t i = 4; i < command.size(); ++i) {
    const bool number_follows = i + 1 < command.size() && (std::isdigit(static_cast<unsigned char>(command[i + 1])) ||
                                                           command[i + 1] == '-');
    if ((command[i] == 'N' || command[i] == 'n') && number_follows) {
      return std::strtoll(command.c_str() + i + 1, nullptr, 10);
    }
  }
  return std::nullopt;
}

}  // namespace

std::string command_word(std::string_view command) {
  std::string word;
  for (const char c : trim(command)) {
    if (c == ' ' || c == '\t' || c == ';' || c == '*') break;
    if (!word.empty() && std::isalpha(static_cast<unsigned char>(c))) break;  // "G1X10": a parameter
    word.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  }
  return word;
}

CheckedLine LineChecker::check(std::string_view raw) const {
  CheckedLine line;
  const std::string_view text = trim(raw);
  if (text.empty() || text[0] == ';') return line;

  // Marlin reads the number with strtol: a sign is allowed (printcore's first line is N-1 M110).
  const std::size_t digits_at = text.size() > 2 && text[1] == '-' ? 2 : 1;
  const bool numbered = (text[0] == 'N' || text[0] == 'n') && text.size() > digits_at &&
                        std::isdigit(static_cast<unsigned char>(text[digits_at]));
  std::size_t body_start = 0;
  if (numbered) {
    std::size_t i = digits_at;
    std::int64_t n = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      n = std::min<std::int64_t>(n * 10 + (text[i] - '0'), INT32_MAX);
      ++i;
    }
    line.number = digits_at == 2 ? -n : n;
    body_start = i;
  }
  // The checksum covers every byte before the last '*' (a comment after it is not covered).
  const auto star = text.rfind('*');
  const bool has_checksum = star != std::string_view::npos && text.find(';') > star;
  line.command = without_comment(text.substr(body_start, has_checksum ? star - body_start : std::string_view::npos));
  line.last_line_after = last_line_;
  if (!numbered && line.command.empty()) return line;

  auto refuse = [&](const char* error, bool duplicate = false) {
    line.verdict = CheckedLine::Verdict::Refused;
    line.error = error;
    line.duplicate = duplicate;
    return line;
  };
  if (has_checksum) {
    const auto sent = parse_checksum(text.substr(star + 1));
    if (!sent || *sent != xor_of(text.substr(0, star))) return refuse("checksum mismatch");
  } else if (numbered) {
    return refuse("No Checksum with line number");
  }

  line.sets_numbering = command_word(line.command) == "M110";
  if (line.sets_numbering) {
    // M110 N<k> sets the numbering to k; a bare numbered M110 takes its own number.
    const auto target = m110_target(line.command);
    if (target) line.last_line_after = *target;
    else if (line.number) line.last_line_after = *line.number;
  } else if (line.number) {
    if (*line.number != last_line_ + 1) {
      return refuse("Line Number is not Last Line Number+1", *line.number <= last_line_);
    }
    line.last_line_after = *line.number;
  }
  line.verdict = CheckedLine::Verdict::Execute;
  return line;
}

}  // namespace nps::virtual_printer
