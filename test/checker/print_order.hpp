// The print order invariant as the checker judges it: no move passes through material printed before it.
#pragma once

#include <string>
#include <vector>

#include "checker/check_options.hpp"
#include "checker/gcode_moves.hpp"
#include "checker/gcode_replay.hpp"
#include "nonplanar_slicer/config/print_config.hpp"

namespace nps::check {

// What the replay of one G-code found against the invariant (docs/print_order.md): every move,
// travel or extrusion, keeps the head's underside (the profile's cone and, where the replay knows
// it, the URDF head) clear of the material deposited before it, the nozzle's own tip zone apart.
struct PrintOrderReport {
  std::vector<Collision> violations;  // in G-code order
  std::size_t moves = 0;
  double deepest_mm = 0.0;  // the largest penetration
  bool holds() const { return violations.empty(); }
  // One line: the count and the deepest, then up to 'max_listed' violations, one per line.
  std::string summary(std::size_t max_listed = 3) const;
};

// Replays 'gcode' (sliced with 'config') and returns every move that breaks the invariant.
PrintOrderReport check_print_order(const std::string& gcode, const PrintConfig& config);
// The same for moves already read (read_moves).
PrintOrderReport check_print_order(const MoveList& moves, const PrintConfig& config);

// The same for a G-code file; throws std::invalid_argument when it cannot be read.
PrintOrderReport check_print_order_of_file(const std::string& gcode_path, const PrintConfig& config);

}  // namespace nps::check
