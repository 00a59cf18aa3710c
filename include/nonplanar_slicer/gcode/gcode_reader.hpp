// Reads Marlin G-code text back into moves: for tests, the time estimate, the CLI and the driver.
#pragma once

#include <cstddef>
#include <istream>
#include <string>
#include <vector>

#include "nonplanar_slicer/gcode/gcode_move.hpp"

namespace nps {

// A line that is not a G0/G1 move (M104, G28, G92, T0, ...), in order with the moves.
struct GcodeCommand {
  int line = 0;                // 1-based line of the text
  std::string code;            // "M104", "G28", ... upper case
  std::string text;            // the line without comment, checksum and line number
  std::size_t move_index = 0;  // how many moves came before it
};

struct ParsedGcode {
  std::vector<GcodeMove> moves;
  std::vector<GcodeCommand> commands;
  int layer_count = 0;  // number of ;LAYER_CHANGE comments
  Vec3 end_position = Vec3::Zero();  // where the head is after the last line
};

// Parses G0/G1/G92/G28/G90/G91/G20/G21/M82/M83 and the ;LAYER_CHANGE, ;TYPE: and ;WIDTH:
// comments of 'in'; keeps other commands as they are. Accepts "N<n> ... *<checksum>" lines.
// Follows Marlin 1.x modes: G91 makes every axis relative, and E is relative while G91 or M83
// is in force. The feedrate before any F is Marlin's default of 25 mm/s.
// Throws InputError naming 'source' and the line for bad numbers and unsupported moves (arcs).
ParsedGcode read_gcode(std::istream& in, const std::string& source = "gcode");

// The same, from text in memory.
ParsedGcode read_gcode_text(const std::string& text, const std::string& source = "gcode");

}  // namespace nps
