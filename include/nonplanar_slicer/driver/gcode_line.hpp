// One G-code line as the Marlin host protocol sends it: comments stripped, numbered, checksummed, checked.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace nps::driver {

// Returns 'raw' without its comments (';' to the end of the line and '(...)' blocks) and without
// surrounding whitespace; tabs become spaces. An empty result means there is nothing to send.
std::string strip_gcode_comment(std::string_view raw);

// Returns the XOR of the bytes of 'text', the checksum Marlin expects after '*'.
std::uint8_t gcode_checksum(std::string_view text);

// Returns "N<n> <command>*<checksum>" (no line feed).
std::string numbered_gcode_line(std::uint32_t n, std::string_view command);

// Returns "" when 'command' (already stripped) may be sent, else what is wrong in words: a numbered
// form longer than 'max_numbered_length' bytes, a byte outside printable ASCII, a '*' (Marlin would
// read it as the checksum). The length is measured with 'line_number', the number the line will
// carry; the default stands for a long job's six-digit numbers.
std::string check_host_command(std::string_view command, std::size_t max_numbered_length = 96,
                               std::uint32_t line_number = 999999);

// True for commands that legitimately run long before their ok (homing, probing, heating and
// waiting, dwell, PID tuning, filament change): G28, G29, M109, M190, M400, G4, M303, M600.
bool is_long_running_command(std::string_view command);

}  // namespace nps::driver
