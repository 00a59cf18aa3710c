// Ironing: lines a fine spacing apart over top surfaces, printed with little flow.
#pragma once

#include <vector>

#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/toolpaths/path_ordering.hpp"

namespace nps {

// Ironing paths over 'top_area' (the top fill's area): zig-zag lines 'spacing_mm' apart along
// 'angle_deg', kept a quarter of 'width_mm' further in so the nozzle stays off the edge.
std::vector<PlanarPath> plan_ironing(const ExPolygons& top_area, double spacing_mm, double angle_deg, double width_mm);

// The flow factor of an ironing line of 'width_mm' on a layer of 'height_mm' that extrudes
// 'flow' (0..1) of the volume a solid layer would put over the ironed area: per mm of line,
// flow x spacing_mm x height_mm, against spacing x height of a normal line (the G-code's flow).
double ironing_flow_factor(double flow, double spacing_mm, double width_mm, double height_mm);

// Per layer, the part of its slice that no layer above covers anywhere (seen from straight
// above): where topmost ironing may run.
std::vector<ExPolygons> areas_open_above(const std::vector<ExPolygons>& slices);

}  // namespace nps
