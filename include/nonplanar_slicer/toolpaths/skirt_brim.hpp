// Skirt (priming loops at a distance) and brim (adhesion loops attached to the first layer).
#pragma once

#include "nonplanar_slicer/geometry/polygon.hpp"

namespace nps {

// Loops around 'first_layer' outwards, touching it, until 'brim_width' is covered; innermost
// first. Holes of the part get no brim.
Polygons make_brim(const ExPolygons& first_layer, coord_t brim_width, coord_t width, coord_t spacing);

// 'loops' loops around the convex hull of 'outline' (the first layer with its brim), the first
// 'distance' from it; innermost first.
Polygons make_skirt(const ExPolygons& outline, int loops, coord_t distance, coord_t spacing);

}  // namespace nps
