// Perimeters: concentric loops inside each island's contour, gap fill, and what is left to fill.
#pragma once

#include <vector>

#include "nonplanar_slicer/geometry/polygon.hpp"

namespace nps {

struct PerimeterOptions {
  int perimeters = 2;
  coord_t width = 450;    // extrusion width
  coord_t spacing = 450;  // centre distance of neighbouring lines
  bool gap_fill = true;
  coord_t infill_overlap = 0;  // the fill area reaches this far under the innermost loop
};

struct PerimeterLoop {
  Polygon polygon;  // counter-clockwise around material: contours CCW, holes CW
  int depth = 0;    // 0 is the external perimeter
  bool is_hole = false;
};

struct GapFillLine {
  Polyline line;
  double width_mm = 0.0;
};

// The perimeters of one island (one ExPolygon of a slice).
struct IslandPerimeters {
  ExPolygon island;
  std::vector<PerimeterLoop> loops;  // outermost first
  std::vector<GapFillLine> gap_fill;
  ExPolygons fill_area;              // inside the innermost loop, for infill
};

// Offsets each island of 'slices' inwards: loop i runs at width/2 + i*spacing from the edge.
// Parts too narrow for a loop but wider than a fifth of a line get a single gap-fill line.
std::vector<IslandPerimeters> generate_perimeters(const ExPolygons& slices,
                                                  const PerimeterOptions& options);

}  // namespace nps
