// Replays G-code beads on a height field and finds walls laid on air and support that touches the part.
#pragma once

#include <string>
#include <vector>

#include "checker/gcode_moves.hpp"
#include "checker/height_field.hpp"

namespace nps::check {

struct BeadSupportOptions {
  // Bead heights where the G-code has no ;HEIGHT: comment.
  double layer_height_mm = 0.2;
  double first_layer_height_mm = 0.3;
  // A wall bead is held when material lies under its footprint no more than this many layer
  // heights below its top (the bed at z = 0 counts as material).
  double max_drop_layers = 2.5;
  double z_distance_mm = 0.2;   // the air support must leave under and over the part
  double xy_distance_mm = 0.6;  // the air between support and part beads beside each other
  double tolerance_mm = 0.05;   // rounding of the G-code and the grid
  double cell_mm = 0.05;  // fine enough to see beads 0.04 mm into each other (spacing < width)
  double sample_step_mm = 0.2;
};

// One sample of a bead that breaks a rule (the worst of its move).
struct BeadFault {
  int line = 0;
  std::string role;
  Vec3 at = Vec3::Zero();
  double gap_mm = 0.0;  // the drop under a wall; the z or xy gap found for support

  std::string describe() const;
};

struct BeadSupportReport {
  std::vector<BeadFault> unsupported_walls;  // walls with nothing within max_drop_layers under them
  std::vector<BeadFault> z_gap_faults;       // support closer than z_distance_mm under or over the part
  std::vector<BeadFault> xy_gap_faults;      // support closer than xy_distance_mm beside the part
  std::size_t wall_samples = 0, support_samples = 0;
  std::size_t wall_samples_on_air = 0;  // wall samples (evenly spaced: a share of the length) on air
  double support_mm3 = 0.0;  // volume of the support beads (width x layer height x length)
};

// Replays 'moves' in order. Walls are the roles "External perimeter", "Perimeter" and
// "Overhang perimeter"; support the roles starting with "Support material".
BeadSupportReport check_bead_support(const MoveList& moves, const GridFrame& frame, const BeadSupportOptions& options);

}  // namespace nps::check
