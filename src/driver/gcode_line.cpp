// The host's view of one G-code line: comment stripping, numbering, checksum and the send check.
#include "nonplanar_slicer/driver/gcode_line.hpp"

#include <cctype>
#include <cstdio>

namespace nps::driver {

std::string strip_gcode_comment(std::string_view raw) {
  std::string code;
  code.reserve(raw.size());
  bool in_parenthesis = false;
  for (const char c : raw) {
    if (in_parenthesis) {
      in_parenthesis = c != ')';
      continue;
    }
    if (c == ';' || c == '\n') break;
    if (c == '(') {
      in_parenthesis = true;
      continue;
    }
    code.push_back(c == '\t' ? ' ' : c);
  }
  const auto first = code.find_first_not_of(" \r");
  if (first == std::string::npos) return "";
  const auto last = code.find_last_not_of(" \r");
  return code.substr(first, last - first + 1);
}

std::uint8_t gcode_checksum(std::string_view text) {
  std::uint8_t checksum = 0;
  for (const char c : text) checksum ^= static_cast<std::uint8_t>(c);
  return checksum;
}

std::string numbered_gcode_line(std::uint32_t n, std::string_view command) {
  std::string line = "N" + std::to_string(n) + " ";
  line.append(command);
  const std::uint8_t checksum = gcode_checksum(line);
  return line + "*" + std::to_string(checksum);
}

std::string check_host_command(std::string_view command, std::size_t max_numbered_length,
                               std::uint32_t line_number) {
  for (std::size_t i = 0; i < command.size(); ++i) {
    const auto byte = static_cast<unsigned char>(command[i]);
    if (byte < 0x20 || byte > 0x7E) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", byte);
      return "byte " + std::string(hex) + " at column " + std::to_string(i + 1) +
             " is not printable ASCII (Marlin reads only bytes 0x20 to 0x7E)";
    }
    if (byte == '*') {
      return "'*' at column " + std::to_string(i + 1) +
             " would be read by Marlin as the start of the checksum";
    }
  }
  const std::size_t length = numbered_gcode_line(line_number, command).size();
  if (length > max_numbered_length) {
    return "line is " + std::to_string(length) + " bytes with its number and checksum, Marlin accepts at most " +
           std::to_string(max_numbered_length);
  }
  return "";
}

bool is_long_running_command(std::string_view command) {
  if (command.size() < 2) return false;
  const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(command[0])));
  if (letter != 'G' && letter != 'M') return false;
  std::size_t i = 1;
  unsigned number = 0;
  bool has_digit = false;
  for (; i < command.size() && std::isdigit(static_cast<unsigned char>(command[i])); ++i) {
    number = number * 10 + static_cast<unsigned>(command[i] - '0');
    has_digit = true;
    if (number > 100000) return false;
  }
  // "G28.1" or "M1090" are other commands: the code ends at a space or the end of the line.
  if (!has_digit || (i < command.size() && command[i] != ' ')) return false;
  if (letter == 'G') return number == 28 || number == 29 || number == 4;
  return number == 109 || number == 190 || number == 400 || number == 303 || number == 600;
}

}  // namespace nps::driver
