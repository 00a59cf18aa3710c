// Splits walls into the pieces over air (overhang perimeters, printed slowly) and the rest.
#pragma once

#include <vector>

#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/toolpaths/path_ordering.hpp"

namespace nps {

// The pieces of the wall 'path' (already opened at its seam) in print order: stretches whose bead
// reaches into 'overhang' (the layer's overhang area, grown by half a line by the caller) become
// OverhangPerimeter, the rest keep their role. A wall wholly on one side comes back as it was.
std::vector<PlanarPath> split_overhanging(const PlanarPath& path, const ExPolygons& overhang);

}  // namespace nps
