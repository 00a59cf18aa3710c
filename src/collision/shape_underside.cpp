// The lowest point of a placed collision shape over the cells of an XY grid.
#include "shape_underside.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fcl/geometry/bvh/BVH_model.h>

namespace nps {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Clips the triangle 'a, b, c' to the XY rectangle 'lo'..'hi' and returns the lowest Z of what
// is left (+infinity: nothing). A plane's lowest point over a polygon is one of its corners.
double lowest_over_rect(const Vec3& a, const Vec3& b, const Vec3& c, const Vec2& lo, const Vec2& hi) {
  std::vector<Vec3> poly = {a, b, c}, next;
  for (int side = 0; side < 4; ++side) {
    const int axis = side / 2;
    const double bound = side % 2 == 0 ? lo[axis] : hi[axis];
    const double sign = side % 2 == 0 ? 1.0 : -1.0;  // inside: sign * (p - bound) >= 0
    next.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec3& p = poly[i];
      const Vec3& q = poly[(i + 1) % poly.size()];
      const double dp = sign * (p[axis] - bound), dq = sign * (q[axis] - bound);
      if (dp >= 0.0) next.push_back(p);
      if ((dp >= 0.0) != (dq >= 0.0)) next.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    poly.swap(next);
    if (poly.empty()) return kInf;
  }
  double lowest = kInf;
  for (const Vec3& p : poly) lowest = std::min(lowest, p.z());
  return lowest;
}

}  // namespace

fcl::AABBd placed_box(const fcl::CollisionObjectd& object) {
  const fcl::AABBd& local = object.collisionGeometry()->aabb_local;
  const Eigen::Isometry3d& pose = object.getTransform();
  const Vec3 centre = pose * local.center();
  const Vec3 half = pose.linear().cwiseAbs() * (0.5 * (local.max_ - local.min_));
  return fcl::AABBd(centre - half, centre + half);
}

CellPatch lowest_over_cells(const fcl::CollisionObjectd& object, const Vec2& min_xy, double cell_mm, int columns,
                            int rows) {
  const fcl::AABBd box = placed_box(object);
  const auto* mesh = dynamic_cast<const fcl::BVHModel<fcl::OBBRSSd>*>(object.collisionGeometry().get());
  auto cell_range = [&](double lo, double hi, double origin, int count, int& first, int& last) {
    first = std::max(0, static_cast<int>(std::floor((lo - origin) / cell_mm)));
    last = std::min(count - 1, static_cast<int>(std::floor((hi - origin) / cell_mm)));
  };
  CellPatch patch;
  int c1, r1;
  cell_range(box.min_.x(), box.max_.x(), min_xy.x(), columns, patch.c0, c1);
  cell_range(box.min_.y(), box.max_.y(), min_xy.y(), rows, patch.r0, r1);
  patch.columns = std::max(0, c1 - patch.c0 + 1);
  patch.rows = std::max(0, r1 - patch.r0 + 1);
  patch.lowest.assign(static_cast<std::size_t>(patch.columns) * patch.rows, mesh ? kInf : box.min_.z());
  if (!mesh) return patch;
  const Eigen::Isometry3d& pose = object.getTransform();
  for (int t = 0; t < mesh->num_tris; ++t) {
    const fcl::Triangle& tri = mesh->tri_indices[t];
    const Vec3 a = pose * mesh->vertices[tri[0]], b = pose * mesh->vertices[tri[1]], c = pose * mesh->vertices[tri[2]];
    const Vec2 lo = a.head<2>().cwiseMin(b.head<2>()).cwiseMin(c.head<2>());
    const Vec2 hi = a.head<2>().cwiseMax(b.head<2>()).cwiseMax(c.head<2>());
    int tc0, tc1, tr0, tr1;
    cell_range(lo.x(), hi.x(), min_xy.x(), columns, tc0, tc1);
    cell_range(lo.y(), hi.y(), min_xy.y(), rows, tr0, tr1);
    for (int r = tr0; r <= tr1; ++r) {
      for (int cc = tc0; cc <= tc1; ++cc) {
        const Vec2 cell_lo = min_xy + Vec2(cc, r) * cell_mm;
        double& low = patch.lowest[static_cast<std::size_t>(r - patch.r0) * patch.columns + (cc - patch.c0)];
        low = std::min(low, lowest_over_rect(a, b, c, cell_lo, cell_lo + Vec2::Constant(cell_mm)));
      }
    }
  }
  return patch;
}

}  // namespace nps
