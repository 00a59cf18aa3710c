// Polygons, polylines and ExPolygons (a contour with holes) in scaled integer coordinates.
#pragma once

#include <vector>

#include "nonplanar_slicer/geometry/point.hpp"

namespace nps {

// A closed loop; the last point connects back to the first (not repeated).
using Polygon = ClipperLib::Path;
using Polygons = ClipperLib::Paths;
// An open path.
using Polyline = ClipperLib::Path;
using Polylines = ClipperLib::Paths;

// One connected region of a layer: the contour is counter-clockwise, the holes clockwise.
struct ExPolygon {
  Polygon contour;
  Polygons holes;
};
using ExPolygons = std::vector<ExPolygon>;

}  // namespace nps
