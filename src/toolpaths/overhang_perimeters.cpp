// Overhang perimeters: a wall's segments are judged by their midpoints against the grown overhang area.
#include "nonplanar_slicer/toolpaths/overhang_perimeters.hpp"

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {

std::vector<PlanarPath> split_overhanging(const PlanarPath& path, const ExPolygons& overhang) {
  if (overhang.empty() || path.points.size() < 2) return {path};
  std::vector<PlanarPath> pieces;
  bool current = false;
  for (std::size_t k = 1; k < path.points.size(); ++k) {
    const Point& a = path.points[k - 1];
    const Point& b = path.points[k];
    const bool over_air = contains(overhang, Point((a.X + b.X) / 2, (a.Y + b.Y) / 2));
    if (pieces.empty() || over_air != current) {
      PlanarPath piece = path;
      piece.role = over_air ? ExtrusionRole::OverhangPerimeter : path.role;
      piece.closed = false;
      piece.points = {a};
      pieces.push_back(std::move(piece));
      current = over_air;
    }
    pieces.back().points.push_back(b);
  }
  if (pieces.size() == 1) pieces.front().closed = path.closed;
  return pieces;
}

}  // namespace nps
