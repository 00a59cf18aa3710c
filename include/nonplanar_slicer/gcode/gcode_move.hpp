// One straight machine move as G-code describes it, shared by the writer, reader and estimator.
#pragma once

#include <string>

#include "nonplanar_slicer/geometry/point.hpp"

namespace nps {

struct GcodeMove {
  Vec3 from = Vec3::Zero();  // mm, machine coordinates
  Vec3 to = Vec3::Zero();
  // Filament position in mm, counted from the start of the program: G92 and relative E do not
  // reset it, so e_to - e_from is always the filament this move pushes (negative: retract).
  double e_from = 0.0;
  double e_to = 0.0;
  double feedrate_mm_s = 0.0;  // the F in force, before any machine limit
  bool is_extrusion = false;   // XYZ moves and E increases
  bool is_travel = false;      // XYZ moves and E does not increase
  bool is_retract = false;     // E decreases (with or without XYZ motion)
  bool is_unretract = false;   // E increases without XYZ motion
  std::string type;            // the last ;TYPE: seen ("" before any)
  int layer = -1;              // how many ;LAYER_CHANGE came before, minus one
  double width_mm = 0.0;       // the last ;WIDTH: seen (0 before any)
  int line = 0;                // 1-based line of the G-code text (0 when not read from text)

  double length_mm() const { return (to - from).norm(); }
  double filament_mm() const { return e_to - e_from; }
  // Sets the is_* flags from the filament pushed and whether an axis moved: the writer and the
  // reader must agree on what an extrusion is.
  void classify(bool moves_axis) {
    const double filament = filament_mm();
    is_extrusion = moves_axis && filament > 0.0;
    is_travel = moves_axis && filament <= 0.0;
    is_retract = filament < 0.0;
    is_unretract = !moves_axis && filament > 0.0;
  }
};

}  // namespace nps
