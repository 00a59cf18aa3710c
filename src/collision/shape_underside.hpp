// The lowest point of a placed collision shape over each cell of an XY grid (private to collision/).
#pragma once

#include <vector>

#include <fcl/math/bv/AABB.h>
#include <fcl/narrowphase/collision_object.h>

#include "nonplanar_slicer/geometry/point.hpp"

namespace nps {

// The box of 'object' as it is placed: its geometry's own box turned with it. FCL's
// computeAABB() answers a rotated cylinder with the box of its sphere (a 300 mm rod then
// covers the whole print), which would defeat every cull.
fcl::AABBd placed_box(const fcl::CollisionObjectd& object);

// The cells of a grid a shape lies over: 'columns' x 'rows' from cell (c0, r0), row-major.
struct CellPatch {
  int c0 = 0, r0 = 0, columns = 0, rows = 0;
  std::vector<double> lowest;
  // The lowest Z on the vertical line through each cell's centre (never below 'lowest').
  std::vector<double> at_centre;
};

// Over the cells of the grid of 'columns' x 'rows' cells of 'cell_mm' from 'min_xy' that the
// placed box of 'object' covers: the lowest Z of 'object' over each cell (+infinity where it is
// not): meshes triangle by triangle, other shapes as their placed box's bottom (lower than the
// shape: the safe side); and the same on each cell's centre line.
CellPatch lowest_over_cells(const fcl::CollisionObjectd& object, const Vec2& min_xy, double cell_mm, int columns,
                            int rows);

}  // namespace nps
