// Infill patterns that are lattices rather than parallel lines: gyroid and hexagonal honeycomb.
#pragma once

#include "nonplanar_slicer/geometry/polygon.hpp"

namespace nps {

// Gyroid (sin x cos y + sin y cos z + sin z cos x = 0) cut at height 'z_mm', scaled so that a
// line every 'solid_spacing' extrudes 'density' of the volume (averaged over a period in z;
// one layer's share varies by about -6..+19 % with its height in the period), rotated by
// 'angle_deg', clipped to 'area'. The lattice is fixed in the bed's frame, so layers and
// islands line up into one 3D gyroid.
Polylines gyroid_lines(const ExPolygons& area, double z_mm, double density, coord_t solid_spacing,
                       double angle_deg);

// Hexagonal (2D) honeycomb, the same in every layer so its walls stack into hexagonal prisms:
// one zig-zag per row of cells (their slanted sides) and the vertical sides as single lines,
// with the cell size that gives 'density' of a solid fill at 'solid_spacing' (length per area
// = 2 / (sqrt(3) x side)), rotated by 'angle_deg', clipped to 'area'.
Polylines honeycomb_lines(const ExPolygons& area, double density, coord_t solid_spacing, double angle_deg);

}  // namespace nps
