// The reachability grid over a part, scanline rasterisation of ExPolygons onto it, and back to polygons.
#include "nonplanar_slicer/nonplanar/cell_grid.hpp"

#include <algorithm>
#include <cmath>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {

CellGrid grid_over(const TriangleMesh& mesh, double cell_mm) {
  constexpr double margin_mm = 1.0;
  const BoundingBox3 b = mesh.bounds();
  CellGrid grid;
  grid.cell_mm = cell_mm;
  grid.origin = b.min.head<2>() - Vec2::Constant(margin_mm);
  const Vec2 size = b.max.head<2>() + Vec2::Constant(margin_mm) - grid.origin;
  grid.columns = std::max(1, static_cast<int>(std::ceil(size.x() / cell_mm)));
  grid.rows = std::max(1, static_cast<int>(std::ceil(size.y() / cell_mm)));
  return grid;
}

std::vector<CellRun> rasterize(const CellGrid& grid, const ExPolygons& areas) {
  // Crossings of every edge with the rows' centre lines, bucketed by row.
  std::vector<std::vector<double>> crossings(static_cast<std::size_t>(std::max(0, grid.rows)));
  auto add_ring = [&](const Polygon& ring) {
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = unscaled_point(ring[i]) - grid.origin, b = unscaled_point(ring[(i + 1) % n]) - grid.origin;
      if (a.y() == b.y()) continue;
      const double lo = std::min(a.y(), b.y()), hi = std::max(a.y(), b.y());
      // Rows whose centre (y + 0.5) * cell lies in [lo, hi).
      const int first = std::max(0, static_cast<int>(std::ceil(lo / grid.cell_mm - 0.5)));
      const int last = std::min(grid.rows - 1, static_cast<int>(std::ceil(hi / grid.cell_mm - 0.5)) - 1);
      for (int row = first; row <= last; ++row) {
        const double y = (row + 0.5) * grid.cell_mm;
        crossings[static_cast<std::size_t>(row)].push_back(a.x() + (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()));
      }
    }
  };
  for (const ExPolygon& e : areas) {
    add_ring(e.contour);
    for (const Polygon& hole : e.holes) add_ring(hole);
  }
  std::vector<CellRun> runs;
  for (int row = 0; row < grid.rows; ++row) {
    std::vector<double>& xs = crossings[static_cast<std::size_t>(row)];
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Cells whose centre (x + 0.5) * cell lies in [xs[k], xs[k + 1]).
      const int x0 = std::max(0, static_cast<int>(std::ceil(xs[k] / grid.cell_mm - 0.5)));
      const int x1 = std::min(grid.columns - 1, static_cast<int>(std::ceil(xs[k + 1] / grid.cell_mm - 0.5)) - 1);
      if (x0 <= x1) runs.push_back({row, x0, x1});
    }
  }
  return runs;
}

ExPolygons cells_to_polygons(const CellGrid& grid, const std::vector<char>& marked) {
  Polygons rectangles;
  for (int y = 0; y < grid.rows; ++y) {
    int x = 0;
    while (x < grid.columns) {
      if (!marked[grid.index(x, y)]) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < grid.columns && marked[grid.index(x, y)]) ++x;
      const Vec2 lo = grid.origin + Vec2(x0, y) * grid.cell_mm, hi = grid.origin + Vec2(x, y + 1) * grid.cell_mm;
      Polygon r;
      r.push_back(scaled_point(lo.x(), lo.y()));
      r.push_back(scaled_point(hi.x(), lo.y()));
      r.push_back(scaled_point(hi.x(), hi.y()));
      r.push_back(scaled_point(lo.x(), hi.y()));
      rectangles.push_back(std::move(r));
    }
  }
  return union_ex(rectangles);
}

MarkedCellCounts::MarkedCellCounts(const CellGrid& grid, const std::vector<char>& marked)
    : columns_(grid.columns), rows_(grid.rows), sums_(static_cast<std::size_t>(grid.columns + 1) * (grid.rows + 1), 0) {
  const std::size_t stride = static_cast<std::size_t>(columns_) + 1;
  for (int y = 0; y < rows_; ++y) {
    long row = 0;
    for (int x = 0; x < columns_; ++x) {
      row += marked[grid.index(x, y)] ? 1 : 0;
      sums_[(y + 1) * stride + x + 1] = sums_[y * stride + x + 1] + row;
    }
  }
}

long MarkedCellCounts::around(int x, int y, int r) const {
  const int x0 = std::max(0, x - r), x1 = std::min(columns_, x + r + 1);
  const int y0 = std::max(0, y - r), y1 = std::min(rows_, y + r + 1);
  if (x0 >= x1 || y0 >= y1) return 0;
  const std::size_t stride = static_cast<std::size_t>(columns_) + 1;
  return sums_[y1 * stride + x1] - sums_[y0 * stride + x1] - sums_[y1 * stride + x0] + sums_[y0 * stride + x0];
}

}  // namespace nps
