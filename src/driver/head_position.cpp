// Where the printhead is, followed from the G-code lines the printer acknowledged: X, Y, Z in
// millimetres (G0/G1/G28/G92, G90/G91, G20/G21) and the layer from the slicer's ;LAYER_CHANGE comments.
#include "nonplanar_slicer/driver/head_position.hpp"

#include "nonplanar_slicer/common/text.hpp"

#include <cctype>
#include <cstdlib>
#include <optional>
#include <string>

namespace nps::driver {
namespace {

// The command part of a line: up to ';', with '(...)' comments removed, upper-cased.
std::string command_of(std::string_view raw) {
  std::string command;
  int parentheses = 0;
  for (char c : raw.substr(0, raw.find(';'))) {
    if (c == '(') ++parentheses;
    else if (c == ')' && parentheses > 0) --parentheses;
    else if (parentheses == 0) command += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return command;
}

// The number after the first word starting with 'letter' (the code word itself is skipped), if any.
// 'present' tells whether the letter appears at all (G28 X has no number).
std::optional<double> word_value(const std::string& command, char letter, bool* present = nullptr) {
  if (present) *present = false;
  std::size_t i = 0;
  // Skip the code word (G1, M104 ...).
  while (i < command.size() && command[i] != ' ' && command[i] != '\t' &&
         !(i > 0 && std::isalpha(static_cast<unsigned char>(command[i])))) {
    ++i;
  }
  for (; i < command.size(); ++i) {
    if (command[i] != letter) continue;
    if (present) *present = true;
    const char* begin = command.c_str() + i + 1;
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    if (end == begin) return std::nullopt;
    return value;
  }
  return std::nullopt;
}

}  // namespace

void HeadPosition::on_acknowledged_line(std::string_view raw_line) {
  const std::size_t semicolon = raw_line.find(';');
  if (semicolon != std::string_view::npos) {
    const std::string_view comment = trim_space(raw_line.substr(semicolon + 1));
    if (comment == "LAYER_CHANGE") ++layer_;
  }
  on_command(command_of(raw_line));
}

void HeadPosition::start_job() {
  for (int axis = 0; axis < 3; ++axis) offset_[axis] = 0;
  relative_ = false;
  mm_per_unit_ = 1.0;
  layer_ = -1;
}

void HeadPosition::on_command(std::string_view command_view) {
  const std::string command(trim_space(command_view));
  if (command.empty() || command[0] != 'G') return;
  char* end = nullptr;
  const long code = std::strtol(command.c_str() + 1, &end, 10);
  if (end == command.c_str() + 1 || (*end != '\0' && *end != ' ' && *end != '\t' &&
                                     !std::isalpha(static_cast<unsigned char>(*end)))) {
    return;  // G1.5, a malformed word: not a move we know
  }
  static const char kAxes[3] = {'X', 'Y', 'Z'};
  switch (code) {
    case 0:
    case 1:
      for (int axis = 0; axis < 3; ++axis) {
        if (const auto value = word_value(command, kAxes[axis])) {
          const double mm = *value * mm_per_unit_;
          machine_[axis] = relative_ ? machine_[axis] + mm : mm + offset_[axis];
        }
      }
      break;
    case 20: mm_per_unit_ = 25.4; break;
    case 21: mm_per_unit_ = 1.0; break;
    case 28: {
      bool any = false;
      bool named[3];
      for (int axis = 0; axis < 3; ++axis) {
        word_value(command, kAxes[axis], &named[axis]);
        any = any || named[axis];
      }
      // G28 alone homes every axis; homing also ends a G92 shift of that axis.
      for (int axis = 0; axis < 3; ++axis) {
        if (any && !named[axis]) continue;
        machine_[axis] = 0;
        offset_[axis] = 0;
      }
      break;
    }
    case 90: relative_ = false; break;
    case 91: relative_ = true; break;
    case 92:
      for (int axis = 0; axis < 3; ++axis) {
        if (const auto value = word_value(command, kAxes[axis])) {
          offset_[axis] = machine_[axis] - *value * mm_per_unit_;
        }
      }
      break;
    default: break;
  }
}

}  // namespace nps::driver
