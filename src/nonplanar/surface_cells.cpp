// SurfaceCells: a surface put on the reachability grid, and the verdict the walk leaves on it.
#include "surface_cells.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/nonplanar/surface_height_field.hpp"

namespace nps {
namespace {

// How far the slices may stand out of a surface's projection by rounding (the old cone check's
// border tolerance).
constexpr double kBorderToleranceMm = 0.1;

// The surface's projection where 'kept' (of its cells) is set.
ExPolygons kept_projection(const CellGrid& grid, const SurfaceCells& sc, const std::vector<char>& kept) {
  std::vector<char> cut(grid.size(), 0);
  bool any = false;
  for (std::size_t k = 0; k < sc.cells.size(); ++k) {
    if (kept[k]) continue;
    cut[static_cast<std::size_t>(sc.cells[k])] = 1;
    any = true;
  }
  return any ? diff_ex(sc.surface->projection, cells_to_polygons(grid, cut)) : sc.surface->projection;
}

int home_layer(const std::vector<Layer>& layers, double z_max) {
  int home = 0;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (layers[i].top_z_mm <= z_max + 1e-9) home = static_cast<int>(i);
  }
  return home;
}

std::string format_area(double mm2) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm2", mm2);
  return text;
}

}  // namespace

SurfaceCells surface_cells(const TriangleMesh& mesh, const CellGrid& grid, NonplanarSurface& s,
                           const std::vector<Layer>& layers, int shells) {
  SurfaceCells sc;
  sc.surface = &s;
  const SurfaceHeightField field(mesh, s.facets);
  std::vector<char> inside(grid.size(), 0);
  for (const CellRun& run : rasterize(grid, s.projection))
    for (int x = run.x0; x <= run.x1; ++x) inside[grid.index(x, run.y)] = 1;
  for (const CellRun& run : rasterize(grid, offset_ex(s.projection, scaled(kBorderToleranceMm)))) {
    for (int x = run.x0; x <= run.x1; ++x) {
      sc.cells.push_back(static_cast<int>(grid.index(x, run.y)));
      sc.tested.push_back(inside[grid.index(x, run.y)]);
      sc.height.push_back(static_cast<float>(field.height_at(grid.centre(x, run.y))));
    }
  }
  sc.kept.assign(sc.cells.size(), 1);
  // A point of the projection left out of every cell lies within half a cell's diagonal of
  // its cell's centre, which lies more than kBorderToleranceMm outside: in a strip along the
  // border, which a cell's width each way bounds with room for the corners.
  double perimeter_mm = 0.0;
  for (const ExPolygon& e : s.projection) {
    perimeter_mm += length_mm(e.contour, true);
    for (const Polygon& hole : e.holes) perimeter_mm += length_mm(hole, true);
  }
  sc.uncovered_bound_mm2 = perimeter_mm * grid.cell_mm;
  sc.lower_blocked.assign(static_cast<std::size_t>(std::max(1, shells)), std::vector<char>(sc.cells.size(), 0));
  // A tip anywhere in the cell may stand this much lower than at the centre.
  sc.tip_allowance = static_cast<float>(grid.cell_mm * std::sqrt(0.5) * std::tan(s.max_slope_deg * M_PI / 180.0));
  sc.home = home_layer(layers, s.z_max_mm);
  return sc;
}

void record_verdict(const CellGrid& grid, SurfaceCells& sc, double min_area_mm2) {
  NonplanarSurface& s = *sc.surface;
  // A surface given up is reported with what was left of it then.
  const std::vector<char>& kept = sc.given_up ? sc.kept_when_given_up : sc.kept;
  if (std::all_of(kept.begin(), kept.end(), [](char k) { return k != 0; })) {
    s.kept_area_mm2 = area_mm2(s.projection);
    return;
  }
  s.projection = kept_projection(grid, sc, kept);
  s.kept_area_mm2 = area_mm2(s.projection);
  s.collision_layer = sc.first_cut_layer;
  std::string parts;
  for (const auto& [part, area] : sc.cut_by_part) parts += (parts.empty() ? "" : ", ") + part + " " + format_area(area);
  char text[160];
  if (s.kept_area_mm2 >= min_area_mm2) {
    s.verdict = SurfaceVerdict::Clipped;
    std::snprintf(text, sizeof text, "collision at layer %d: clipped to %.1f of %.1f mm2 (unreachable: ",
                  s.collision_layer + 1, s.kept_area_mm2, s.area_mm2);
  } else {
    s.verdict = SurfaceVerdict::Rejected;
    std::snprintf(text, sizeof text,
                  "collision at layer %d: %.1f mm2 reachable, below nonplanar_min_area_mm2 %.1f (unreachable: ",
                  s.collision_layer + 1, s.kept_area_mm2, min_area_mm2);
    s.kept_area_mm2 = 0.0;
    s.projection.clear();
  }
  s.reason = std::string(text) + parts + ")";
}

}  // namespace nps
