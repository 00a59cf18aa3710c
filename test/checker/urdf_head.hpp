// The printer's head from its URDF as the checker sees it: each link's collision solids as triangles, placed relative to the nozzle tip in the axes the link follows it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "nonplanar_slicer/geometry/point.hpp"

namespace nps::check {

// One link's collision geometry in millimetres, in the print bed's axes. In an axis the link
// follows the tip (it moves with the nozzle there), a coordinate is an offset from the tip; in
// an axis it does not (a gantry rod that stays put while the head runs along it), the coordinate
// is where it is on the bed. z is always the height above the tip: a link that does not rise
// and fall with the nozzle is on the bed's side and is left out (see HeadModel::left_out).
struct HeadSolid {
  std::string link;
  bool follows_x = true, follows_y = true;
  // Closed solids made of triangles that contain the URDF's shapes (cylinders and spheres are
  // circumscribed, so the solid never lies inside the real one anywhere).
  std::vector<std::array<Vec3, 3>> triangles;
};

struct HeadModel {
  std::string robot;
  std::vector<HeadSolid> solids;  // only links with collision geometry
  // Links with collision geometry that do not move with the nozzle in z (the bed and what rides
  // on it), with why: they cannot pass over material printed on the bed.
  std::vector<std::string> left_out;
};

// The frames the checker looks for: the G-code origin on the bed and the point that prints.
constexpr const char* kBedLink = "print_bed";
constexpr const char* kTipLink = "nozzle_tip";

// Reads 'urdf_path' with urdfdom: fixed and prismatic joints only (mimics allowed), a link
// 'print_bed' and a link 'nozzle_tip' the joints move in x, y and z. The tip follows the G-code
// (x, y, z); each link's place on the bed is then an affine function of it, and the link follows
// the tip in an axis when that function's derivative there is 1 (0: it stays put; anything else,
// a link moving at an angle or at another rate, is refused). Mesh names package://nonplanar_slicer/...
// resolve under 'package_dir', relative ones next to the URDF. Throws std::invalid_argument
// naming the file and the problem.
HeadModel read_urdf_head(const std::string& urdf_path, const std::string& package_dir);

}  // namespace nps::check
