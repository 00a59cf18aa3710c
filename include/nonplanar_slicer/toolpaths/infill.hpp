// Infill patterns: rectilinear (zig-zag), grid, concentric, gyroid and honeycomb, at any density.
#pragma once

#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/geometry/polygon.hpp"

namespace nps {

struct FillOptions {
  InfillPattern pattern = InfillPattern::Rectilinear;
  double density = 1.0;     // 0..1 of a solid fill
  double angle_deg = 45.0;  // line direction (rectilinear and grid)
  coord_t spacing = 450;    // line centre distance at 100 %
  double z_mm = 0.0;        // height of the layer (the gyroid's cut)
};

struct FillPaths {
  Polylines lines;  // open paths
  Polygons loops;   // closed paths (concentric)
};

// Fills 'area' with 'options.pattern'. Lines are spaced spacing / density apart and end half a
// spacing inside the edge; rectilinear lines next to each other are joined into zig-zags where
// the link stays inside 'area'.
FillPaths fill_area(const ExPolygons& area, const FillOptions& options);

}  // namespace nps
