// Skirt and brim loops by outward offsets.
#include "nonplanar_slicer/toolpaths/skirt_brim.hpp"

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {

Polygons make_brim(const ExPolygons& first_layer, coord_t brim_width, coord_t width, coord_t spacing) {
  Polygons loops;
  if (brim_width <= 0 || first_layer.empty()) return loops;
  ExPolygons outer;
  for (const ExPolygon& e : first_layer) outer.push_back({e.contour, {}});
  for (coord_t inset = width / 2; inset + width / 2 <= brim_width + width / 4; inset += spacing) {
    for (const ExPolygon& e : offset_ex(outer, inset)) loops.push_back(e.contour);
  }
  return loops;
}

Polygons make_skirt(const ExPolygons& outline, int loops, coord_t distance, coord_t spacing) {
  Polygons out;
  if (loops <= 0 || outline.empty()) return out;
  Polygon points;
  for (const ExPolygon& e : outline) points.insert(points.end(), e.contour.begin(), e.contour.end());
  const ExPolygons hull = {{convex_hull(points), {}}};
  for (int i = 0; i < loops; ++i) {
    for (const ExPolygon& e : offset_ex(hull, distance + spacing / 2 + i * spacing)) {
      out.push_back(e.contour);
    }
  }
  return out;
}

}  // namespace nps
