// The height of a nonplanar surface under any (x, y), through a grid index over its facets, and
// the projection of 2D toolpaths onto it.
#pragma once

#include <cstdint>
#include <vector>

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps {

class SurfaceHeightField {
 public:
  // Indexes 'facets' of 'mesh' (the upward facets of one surface) in a uniform XY grid.
  SurfaceHeightField(const TriangleMesh& mesh, const std::vector<int>& facets);

  // The surface's z at 'xy'. Points on facet edges and vertices count as inside; a point just
  // off the surface (rounding at its border) takes the height of the nearest facet point.
  double height_at(const Vec2& xy) const;

  // Projects the polyline 'xy' onto the surface lowered by 'depth_mm'. Each segment is split
  // wherever it crosses a facet edge, so the path follows the surface instead of cutting
  // through it.
  std::vector<Vec3> project_path(const std::vector<Vec2>& xy, double depth_mm) const;

 private:
  struct Facet {
    Vec2 a, b, c;
    double zx, zy, z0;  // the facet's plane: z = zx * x + zy * y + z0
  };
  std::size_t cell_of(int ix, int iy) const { return static_cast<std::size_t>(iy) * nx_ + static_cast<std::size_t>(ix); }
  int clamp_x(double x) const;
  int clamp_y(double y) const;
  // Facet indices in the cells within 'radius' cells of the cell holding 'xy'.
  void gather(const Vec2& xy, int radius, std::vector<std::uint32_t>& out) const;
  // Calls visit(cell) for every cell segment p-q passes through, in order.
  template <typename Visit>
  void for_cells_along(const Vec2& p, const Vec2& q, Visit visit) const;
  double plane_z(const Facet& f, const Vec2& p) const { return f.zx * p.x() + f.zy * p.y() + f.z0; }

  std::vector<Facet> facets_;
  Vec2 origin_ = Vec2::Zero();
  double cell_mm_ = 1.0;
  std::size_t nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> cell_start_;  // CSR: facets of cell k are entries[start[k]..start[k+1])
  std::vector<std::uint32_t> cell_entries_;
};

}  // namespace nps
