// The checker's own G-code reader: every G0/G1 as a straight move with its bead width, role and nonplanar shell.
#pragma once

#include <string>
#include <vector>

#include "nonplanar_slicer/geometry/point.hpp"

namespace nps::check {

struct Move {
  int line = 0;  // 1-based line of the G-code text
  Vec3 from = Vec3::Zero(), to = Vec3::Zero();
  bool extrusion = false;  // E grows while the head moves in XY
  double filament_mm = 0.0;  // how far E moved during the move
  double width_mm = 0.0;   // last ;WIDTH: (the default before the first)
  double height_mm = 0.0;  // last ;HEIGHT: (0 before the first)
  int surface = -1;        // ;NONPLANAR:surface <id>, -1 after ;NONPLANAR:none or before any
  double depth_mm = 0.0;   // ;NONPLANAR:... depth <mm>: 0 is the visible top shell
  int role = -1;           // index into MoveList::roles of the last ;TYPE:, -1 before any
  double layer_z_mm = 0.0;       // last ;Z: (the top of the planar layer)
  double layer_height_mm = 0.0;  // the first ;HEIGHT: after the last ;LAYER_CHANGE
};

struct MoveList {
  std::vector<Move> moves;
  std::vector<std::string> roles;  // ;TYPE: names in order of first use
  int layer_changes = 0;           // ;LAYER_CHANGE count
};

// Reads 'gcode' (G90/G91, M82/M83, G92, G28, G0/G1 with X Y Z E F; other commands are
// skipped). Moves of zero length are dropped. Throws std::invalid_argument naming the line for
// a malformed number or a NONPLANAR comment it cannot read.
MoveList read_moves(const std::string& gcode, double default_width_mm);

}  // namespace nps::check
