// The lowest point of a placed collision shape over the cells of an XY grid.
#include "shape_underside.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <tbb/parallel_for.h>

namespace nps {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Clips the triangle 'a, b, c' to the XY rectangle 'lo'..'hi' and returns the lowest Z of what
// is left (+infinity: nothing). A plane's lowest point over a polygon is one of its corners.
double lowest_over_rect(const Vec3& a, const Vec3& b, const Vec3& c, const Vec2& lo, const Vec2& hi) {
  // A triangle clipped by four sides has at most 7 corners; fixed arrays keep the clip, run
  // for every cell under every triangle of a link's mesh, free of allocations.
  std::array<Vec3, 8> poly = {a, b, c}, next;
  std::size_t count = 3;
  for (int side = 0; side < 4; ++side) {
    const int axis = side / 2;
    const double bound = side % 2 == 0 ? lo[axis] : hi[axis];
    const double sign = side % 2 == 0 ? 1.0 : -1.0;  // inside: sign * (p - bound) >= 0
    std::size_t kept = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const Vec3& p = poly[i];
      const Vec3& q = poly[(i + 1) % count];
      const double dp = sign * (p[axis] - bound), dq = sign * (q[axis] - bound);
      if (dp >= 0.0) next[kept++] = p;
      if ((dp >= 0.0) != (dq >= 0.0)) next[kept++] = p + (q - p) * (dp / (dp - dq));
    }
    poly.swap(next);
    count = kept;
    if (count == 0) return kInf;
  }
  double lowest = kInf;
  for (std::size_t i = 0; i < count; ++i) lowest = std::min(lowest, poly[i].z());
  return lowest;
}

// The x extent of the triangle's XY projection between the lines y = 'lo' and y = 'hi' (its
// corners there and where its edges cross them). False when it does not reach the band.
bool x_range_in_band(const Vec3& a, const Vec3& b, const Vec3& c, double lo, double hi, double& x_lo, double& x_hi) {
  x_lo = kInf;
  x_hi = -kInf;
  const Vec3* corners[3] = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) {
    const Vec3& p = *corners[i];
    const Vec3& q = *corners[(i + 1) % 3];
    if (p.y() >= lo && p.y() <= hi) {
      x_lo = std::min(x_lo, p.x());
      x_hi = std::max(x_hi, p.x());
    }
    for (double line : {lo, hi}) {
      if ((p.y() - line) * (q.y() - line) >= 0.0 || p.y() == q.y()) continue;
      const double x = p.x() + (q.x() - p.x()) * (line - p.y()) / (q.y() - p.y());
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
    }
  }
  return x_lo <= x_hi;
}

// How a triangle's XY projection lies over a rectangle, from its edges' sides at the corners:
// most cells under a large triangle are wholly inside or outside it and need no clipping.
class TriangleCover {
 public:
  enum Result { kMisses, kCovers, kPartly };

  TriangleCover(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec2 p[3] = {a.head<2>(), b.head<2>(), c.head<2>()};
    const double area2 = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    // Seen edge-on from above (a wall), or too thin to tell inside from out: clip it.
    flat_ = std::abs(area2) < 1e-12;
    if (flat_) return;
    const double sign = area2 > 0.0 ? 1.0 : -1.0;  // inside: on the left of each edge, counter-clockwise
    for (int e = 0; e < 3; ++e) {
      const Vec2& from = p[e];
      const Vec2& to = p[(e + 1) % 3];
      normal_[e] = sign * Vec2(-(to - from).y(), (to - from).x());
      offset_[e] = -normal_[e].dot(from);
    }
    // z = slope . xy + z0 over the triangle's plane.
    const Vec3 n = (b - a).cross(c - a);
    slope_ = Vec2(-n.x() / n.z(), -n.y() / n.z());
    z0_ = a.z() - slope_.dot(a.head<2>());
  }

  Result of(const Vec2& lo, const Vec2& hi) const {
    if (flat_) return kPartly;
    const Vec2 corners[4] = {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
    bool all_inside = true;
    for (int e = 0; e < 3; ++e) {
      int inside = 0;
      for (const Vec2& corner : corners) inside += normal_[e].dot(corner) + offset_[e] >= 0.0 ? 1 : 0;
      if (inside == 0) return kMisses;  // the whole cell beyond one edge
      all_inside &= inside == 4;
    }
    return all_inside ? kCovers : kPartly;
  }

  // True when 'p' lies in the triangle (its border included); never for a triangle seen edge-on.
  bool contains(const Vec2& p) const {
    if (flat_) return false;
    for (int e = 0; e < 3; ++e)
      if (normal_[e].dot(p) + offset_[e] < 0.0) return false;
    return true;
  }
  double z_at(const Vec2& p) const { return slope_.dot(p) + z0_; }

  // The plane's lowest point over a rectangle wholly inside: one of its corners.
  double lowest_at_corners(const Vec2& lo, const Vec2& hi) const {
    const double x = slope_.x() >= 0.0 ? lo.x() : hi.x();
    const double y = slope_.y() >= 0.0 ? lo.y() : hi.y();
    return slope_.dot(Vec2(x, y)) + z0_;
  }

 private:
  bool flat_ = false;
  Vec2 normal_[3];
  double offset_[3] = {0.0, 0.0, 0.0};
  Vec2 slope_ = Vec2::Zero();
  double z0_ = 0.0;
};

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
  patch.at_centre = patch.lowest;
  if (!mesh) return patch;
  // The placed triangles, then the rows side by side: each row is written by one task, and a
  // cell's lowest point does not depend on the order its triangles come in.
  struct Placed {
    Vec3 a, b, c;
    int c0, c1, r0, r1;  // the cells under its XY box
    TriangleCover cover;
  };
  std::vector<Placed> placed;
  placed.reserve(static_cast<std::size_t>(mesh->num_tris));
  const Eigen::Isometry3d& pose = object.getTransform();
  for (int t = 0; t < mesh->num_tris; ++t) {
    const fcl::Triangle& tri = mesh->tri_indices[t];
    const Vec3 a = pose * mesh->vertices[tri[0]], b = pose * mesh->vertices[tri[1]], c = pose * mesh->vertices[tri[2]];
    const Vec2 lo = a.head<2>().cwiseMin(b.head<2>()).cwiseMin(c.head<2>());
    const Vec2 hi = a.head<2>().cwiseMax(b.head<2>()).cwiseMax(c.head<2>());
    int tc0, tc1, tr0, tr1;
    cell_range(lo.x(), hi.x(), min_xy.x(), columns, tc0, tc1);
    cell_range(lo.y(), hi.y(), min_xy.y(), rows, tr0, tr1);
    if (tc0 > tc1 || tr0 > tr1) continue;
    placed.push_back({a, b, c, tc0, tc1, tr0, tr1, TriangleCover(a, b, c)});
  }
  tbb::parallel_for(patch.r0, patch.r0 + patch.rows, [&](int r) {
    // The band of this row, and the columns each triangle reaches within it.
    const double band_lo = min_xy.y() + r * cell_mm, band_hi = band_lo + cell_mm;
    for (const Placed& p : placed) {
      if (r < p.r0 || r > p.r1) continue;
      double x_lo, x_hi;
      if (!x_range_in_band(p.a, p.b, p.c, band_lo, band_hi, x_lo, x_hi)) continue;
      int rc0, rc1;
      cell_range(x_lo, x_hi, min_xy.x(), columns, rc0, rc1);
      rc0 = std::max(rc0, p.c0);
      rc1 = std::min(rc1, p.c1);
      for (int cc = rc0; cc <= rc1; ++cc) {
        const Vec2 cell_lo = min_xy + Vec2(cc, r) * cell_mm;
        const Vec2 cell_hi = cell_lo + Vec2::Constant(cell_mm);
        const std::size_t i = static_cast<std::size_t>(r - patch.r0) * patch.columns + (cc - patch.c0);
        double& low = patch.lowest[i];
        switch (p.cover.of(cell_lo, cell_hi)) {
          case TriangleCover::kMisses: break;
          case TriangleCover::kCovers: low = std::min(low, p.cover.lowest_at_corners(cell_lo, cell_hi)); break;
          case TriangleCover::kPartly: low = std::min(low, lowest_over_rect(p.a, p.b, p.c, cell_lo, cell_hi)); break;
        }
        const Vec2 centre = cell_lo + Vec2::Constant(0.5 * cell_mm);
        if (p.cover.contains(centre)) patch.at_centre[i] = std::min(patch.at_centre[i], p.cover.z_at(centre));
      }
    }
  });
  return patch;
}

}  // namespace nps
