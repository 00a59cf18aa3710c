// The review of projected nonplanar toolpaths by the URDF printhead, and what it cuts out of
// the surfaces for the next planning round.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "nonplanar_slicer/collision/head_collision_check.hpp"
#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/nonplanar/nonplanar_surface.hpp"

namespace nps {

// What the head cannot print of one surface, and why (the first collision, in words).
struct HeadCut {
  ExPolygons area;
  std::string reason;
};

HeadCheckOptions head_check_options(const PrintConfig& config);

// Adds to 'cuts' the area around every colliding nozzle position of 'collisions' ('radius_mm'
// around each), per surface.
void add_head_cuts(const std::vector<HeadCollision>& collisions, double radius_mm,
                   std::map<int, HeadCut>& cuts);

// Cuts 'cuts' out of the surfaces that passed the cone check: clipped while at least
// 'min_area_mm2' remains, rejected otherwise, the reason naming the link.
void apply_head_cuts(const std::map<int, HeadCut>& cuts, double min_area_mm2,
                     std::vector<NonplanarSurface>& surfaces);

// "link 'fan_shroud' hits printed material at (x, y, z) in layer n (while travelling)".
std::string describe(const HeadCollision& collision);

}  // namespace nps
