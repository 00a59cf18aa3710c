// Print order inside a layer: nearest neighbour, reversible open paths, seams on loops.
#pragma once

#include <vector>

#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"

namespace nps {

// A path before it has a place in the print order (2D, scaled).
struct PlanarPath {
  ExtrusionRole role = ExtrusionRole::Perimeter;
  Polyline points;  // a closed loop does not repeat its first point
  bool closed = false;
  double width_mm = 0.45;
};

// Where loops start: the nearest vertex to the head, the vertex nearest a fixed point shared
// by all layers (so seams line up), or the rearmost vertex.
struct SeamOptions {
  SeamPosition position = SeamPosition::Aligned;
  Point aligned_reference;  // used by Aligned
};

// Orders 'paths' greedily, each next one the nearest to where the last ended; open paths may
// be reversed, loops are opened at their seam and repeat their first point at the end.
// 'position' is the head's position, updated to the end of the last path.
void order_nearest(std::vector<PlanarPath>& paths, Point& position, const SeamOptions& seam);

// Index of the vertex of 'loop' where printing starts.
std::size_t choose_seam(const Polyline& loop, const Point& position, const SeamOptions& seam);

}  // namespace nps
