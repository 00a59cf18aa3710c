// A square-cell grid over the bed for the reachability check, and polygons rasterised onto it.
#pragma once

#include <cstddef>
#include <vector>

#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps {

struct CellGrid {
  Vec2 origin = Vec2::Zero();  // corner of cell (0, 0)
  double cell_mm = 0.25;
  int columns = 0, rows = 0;

  std::size_t size() const { return static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows); }
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * columns + x; }
  Vec2 centre(int x, int y) const { return origin + Vec2(x + 0.5, y + 0.5) * cell_mm; }
  Vec2 centre(std::size_t i) const { return centre(static_cast<int>(i % columns), static_cast<int>(i / columns)); }
};

// A grid of 'cell_mm' cells over the mesh's footprint and a millimetre around it (material
// beyond the part's bounds does not exist; the margin keeps the border cells honest).
CellGrid grid_over(const TriangleMesh& mesh, double cell_mm);

// Cells x0..x1 (inclusive) of row y.
struct CellRun {
  int y, x0, x1;
};

// The runs of cells of 'grid' whose centres lie inside 'areas' (even-odd over contours and
// holes), row by row.
std::vector<CellRun> rasterize(const CellGrid& grid, const ExPolygons& areas);

// How many cells of a grid are marked within a square around any cell, in constant time (a
// summed-area table), so a walk can ask whether anything changed near a point.
class MarkedCellCounts {
 public:
  MarkedCellCounts(const CellGrid& grid, const std::vector<char>& marked);
  // The marked cells within 'r' cells (Chebyshev distance) of cell (x, y).
  long around(int x, int y, int r) const;

 private:
  int columns_, rows_;
  std::vector<long> sums_;  // (columns + 1) x (rows + 1): marked cells below and left of each corner
};

// The cells 'marked' as polygons: each run of marked cells of a row as its rectangle, united.
ExPolygons cells_to_polygons(const CellGrid& grid, const std::vector<char>& marked);

}  // namespace nps
