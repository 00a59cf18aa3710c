// Replays G-code moves on a height field of deposited material and tests the head's cone at every sample of every move.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "checker/check_options.hpp"
#include "checker/gcode_moves.hpp"
#include "checker/head_underside.hpp"
#include "checker/height_field.hpp"

namespace nps::check {

// One move whose head (cone or URDF link) met material deposited before it (its deepest sample).
struct Collision {
  int line = 0;                 // G-code line of the move
  bool travel = false;          // false: an extrusion
  Vec3 tip = Vec3::Zero();      // nozzle tip at the deepest sample
  Vec3 contact = Vec3::Zero();  // the material cell (centre, top) deepest in the head
  // Cone: material top (capped at the cone top) above the cone surface; a link: material top
  // above the link's underside there.
  double penetration_mm = 0.0;
  // Cone: how far the contact lies inside the cone horizontally; a link: how far it is from the tip.
  double horizontal_mm = 0.0;
  std::string part;             // what of the head it hit: "cone" or the URDF link's name
  int contact_line = 0;         // G-code line of the bead that put the contact's top there
  int move_surface = -1;        // the move's ;NONPLANAR: surface (-1 planar)
  double move_depth_mm = 0.0;
  int contact_surface = -1;  // the contact bead's surface (-1 planar)
  std::string role;          // the move's ;TYPE:

  std::string describe() const;
};

struct Replay {
  explicit Replay(const GridFrame& frame) : printed(frame) {}
  HeightField printed;               // final top of deposited material
  std::vector<int> top_line;         // per cell: line of the bead that set its top (0: none)
  std::vector<int> top_surface;      // per cell: that bead's surface (-1 planar or none)
  std::vector<int> visible_surface;  // per cell: surface of the last depth-0 bead over it (-1 none)
  // The same within CheckOptions::kept_margin_mm more: the area printed as a top shell, with the
  // slivers between beads that meet at a slant closed.
  std::vector<int> kept_surface;
  std::vector<Collision> collisions;  // in G-code order
  std::size_t extrusions = 0, travels = 0, samples = 0;
};

// The frame covering every extrusion of 'moves' (widened by the bead width) and 'also_lo'..'also_hi'.
GridFrame frame_for(const MoveList& moves, const Vec2& also_lo, const Vec2& also_hi, double cell_mm);

// Replays 'moves' in order on 'frame': each move is tested every sample_step_mm against the
// material deposited before it, under the cone and/or the URDF head of 'options', then an extrusion adds its bead (top at the nozzle Z, as wide
// as its width; cells whose centre lies within half the width of the path).
Replay replay_moves(const MoveList& moves, const CheckOptions& options, const GridFrame& frame);

}  // namespace nps::check
