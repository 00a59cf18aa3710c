// The highest bead top over a 2D grid, for the head check's culls (private to collision/).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "nonplanar_slicer/geometry/point.hpp"

namespace nps {

// The highest bead top over a 2D grid of square cells. A cell counts a bead when it overlaps
// the bead's XY bounds (pieces no longer than a cell), so every answer errs on the high side.
class TopHeightGrid {
 public:
  // Covers 'min_xy'..'max_xy'; the cells start at multiples of 'cell_mm' (so cells of the
  // voxel size are the octree's voxel columns).
  TopHeightGrid(const Vec2& min_xy, const Vec2& max_xy, double cell_mm) : cell_(cell_mm) {
    origin_ = (min_xy / cell_).array().floor().matrix() * cell_;
    columns_ = std::max(1, static_cast<int>(std::ceil((max_xy.x() - origin_.x()) / cell_)));
    rows_ = std::max(1, static_cast<int>(std::ceil((max_xy.y() - origin_.y()) / cell_)));
    top_.assign(static_cast<std::size_t>(columns_) * rows_, -std::numeric_limits<double>::infinity());
  }

  void add(const Vec3& from, const Vec3& to, double radius_mm) {
    const int pieces = piece_count(from, to);
    for (int i = 0; i < pieces; ++i) {
      const Vec3 a = from + (to - from) * (static_cast<double>(i) / pieces);
      const Vec3 b = from + (to - from) * (static_cast<double>(i + 1) / pieces);
      const double z = std::max(a.z(), b.z());
      visit(a.head<2>().cwiseMin(b.head<2>()) - Vec2::Constant(radius_mm),
            a.head<2>().cwiseMax(b.head<2>()) + Vec2::Constant(radius_mm),
            [&](std::size_t cell) { top_[cell] = std::max(top_[cell], z); });
    }
    highest_ = std::max(highest_, std::max(from.z(), to.z()));
  }

  // The highest top over the cells overlapping 'min_xy'..'max_xy' (-infinity: none).
  double max_in(const Vec2& min_xy, const Vec2& max_xy) const {
    double result = -std::numeric_limits<double>::infinity();
    visit(min_xy, max_xy, [&](std::size_t cell) { result = std::max(result, top_[cell]); });
    return result;
  }

  // The highest top within 'radius_mm' of the XY segment 'from'..'to'.
  double max_near(const Vec3& from, const Vec3& to, double radius_mm) const {
    const int pieces = piece_count(from, to);
    double result = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < pieces; ++i) {
      const Vec2 a = (from + (to - from) * (static_cast<double>(i) / pieces)).head<2>();
      const Vec2 b = (from + (to - from) * (static_cast<double>(i + 1) / pieces)).head<2>();
      result = std::max(result, max_in(a.cwiseMin(b) - Vec2::Constant(radius_mm),
                                       a.cwiseMax(b) + Vec2::Constant(radius_mm)));
    }
    return result;
  }

  double highest() const { return highest_; }
  double cell_mm() const { return cell_; }
  // The cell of 'x', unclamped: callers check it with top().
  int column(double x) const { return static_cast<int>(std::floor((x - origin_.x()) / cell_)); }
  int row(double y) const { return static_cast<int>(std::floor((y - origin_.y()) / cell_)); }
  Vec2 cell_min(int c, int r) const { return origin_ + Vec2(c, r) * cell_; }
  double top(int c, int r) const {
    if (c < 0 || r < 0 || c >= columns_ || r >= rows_) return -std::numeric_limits<double>::infinity();
    return top_[static_cast<std::size_t>(r) * columns_ + c];
  }

 private:
  int piece_count(const Vec3& from, const Vec3& to) const {
    return std::max(1, static_cast<int>(std::ceil((to - from).head<2>().norm() / cell_)));
  }

  // Calls 'f(cell index)' for every cell overlapping 'min_xy'..'max_xy'.
  template <typename Visit>
  void visit(const Vec2& min_xy, const Vec2& max_xy, Visit f) const {
    const int c0 = std::max(0, column(min_xy.x())), r0 = std::max(0, row(min_xy.y()));
    const int c1 = std::min(columns_ - 1, column(max_xy.x())), r1 = std::min(rows_ - 1, row(max_xy.y()));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) f(static_cast<std::size_t>(r) * columns_ + c);
  }

  double cell_;
  Vec2 origin_;
  int columns_ = 1, rows_ = 1;
  std::vector<double> top_;
  double highest_ = -std::numeric_limits<double>::infinity();
};

}  // namespace nps
