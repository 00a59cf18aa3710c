// Surface classification: which part of each layer's fill area is top, bottom, solid or sparse.
#pragma once

#include <vector>

#include "nonplanar_slicer/geometry/polygon.hpp"

namespace nps {

enum class SurfaceType {
  Top,            // nothing above it: the visible top skin
  Bottom,         // nothing below it: on the bed or over air
  InternalSolid,  // shells under a top or over a bottom
  Internal,       // sparse infill
};

// A layer's fill area split by type; the four sets do not overlap.
struct LayerSurfaces {
  ExPolygons top;
  ExPolygons bottom;
  ExPolygons internal_solid;
  ExPolygons internal;
};

struct ClassifyOptions {
  int top_solid_layers = 3;
  int bottom_solid_layers = 3;
  // Sparse areas smaller than this become solid: sparse infill cannot hold up a skin there.
  double min_sparse_area_mm2 = 1.0;
  bool sparse_infill = true;  // false at 0 % density: sparse areas stay empty
};

// Classifies 'fill_areas' (inside the perimeters, per layer) against 'slices' (the full
// contours, per layer): top where the layer above has no slice, bottom where the layer below
// has none (the first layer is all bottom), internal solid where a top lies within
// top_solid_layers above or a bottom within bottom_solid_layers below, the rest sparse.
// Tops inside 'covered' (per layer, may be empty) lie under a nonplanar stack: they are no tops
// and grow no shells; there, the fill under the walls of the layer above is internal solid (the
// layers step up under the stack, and those walls would stand on sparse infill).
std::vector<LayerSurfaces> classify_surfaces(const std::vector<ExPolygons>& slices,
                                             const std::vector<ExPolygons>& fill_areas,
                                             const ClassifyOptions& options,
                                             const std::vector<ExPolygons>& covered = {});

}  // namespace nps
