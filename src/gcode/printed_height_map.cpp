// PrintedHeightMap: a dense grid of the highest printed Z, marked and queried piece by piece.
#include "nonplanar_slicer/gcode/printed_height_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace nps {

namespace {

constexpr double kNothing = -std::numeric_limits<double>::infinity();
// Positions are rounded to 1 µm before they reach the map; a move level with the bead top
// (what every planar layer does) must count as above it.
constexpr double kToleranceMm = 1e-6;

// Narrows [lo, hi] to the x where the line at height 'y' meets the points within 'reach' of
// the segment a..b (a capsule: convex, so what it leaves of the line is one interval).
// False when the line misses it.
bool capsule_row(const Vec2& a, const Vec2& b, double reach, double y, double& lo, double& hi) {
  double first = std::numeric_limits<double>::infinity(), last = -first;
  for (const Vec2* end : {&a, &b}) {  // the two end discs
    const double dy = y - end->y();
    const double half_sq = reach * reach - dy * dy;
    if (half_sq < 0.0) continue;
    const double half = std::sqrt(half_sq);
    first = std::min(first, end->x() - half);
    last = std::max(last, end->x() + half);
  }
  const Vec2 d = b - a;
  const double length = d.norm();
  if (length > 0.0) {  // the band along the segment: |n.(p - a)| <= reach, 0 <= u.(p - a) <= length
    const Vec2 u = d / length, n(-u.y(), u.x());
    double band_lo = -std::numeric_limits<double>::infinity(), band_hi = -band_lo;
    bool empty = false;
    // c0 + c1 * x within [low, high], for p = (x, y).
    const auto clip = [&](double c0, double c1, double low, double high) {
      if (c1 == 0.0) {
        if (c0 < low || c0 > high) empty = true;
        return;
      }
      double x0 = (low - c0) / c1, x1 = (high - c0) / c1;
      if (x0 > x1) std::swap(x0, x1);
      band_lo = std::max(band_lo, x0);
      band_hi = std::min(band_hi, x1);
    };
    clip(n.x() * -a.x() + n.y() * (y - a.y()), n.x(), -reach, reach);
    clip(u.x() * -a.x() + u.y() * (y - a.y()), u.x(), 0.0, length);
    if (!empty && band_lo <= band_hi) {
      first = std::min(first, band_lo);
      last = std::max(last, band_hi);
    }
  }
  if (first > last) return false;
  lo = first;
  hi = last;
  return true;
}

}  // namespace

PrintedHeightMap::PrintedHeightMap(const Vec2& min_xy, const Vec2& max_xy, double cell_mm)
    : origin_(min_xy), cell_mm_(cell_mm), columns_(0), rows_(0) {
  if (!(min_xy.x() <= max_xy.x() && min_xy.y() <= max_xy.y()) || !(cell_mm > 0.0)) return;
  const Vec2 size = max_xy - min_xy;
  // Coarser cells for huge areas: the map only ever errs on the safe (higher) side.
  while ((size.x() / cell_mm_ + 1.0) * (size.y() / cell_mm_ + 1.0) > kMaxCells) cell_mm_ *= 2.0;
  columns_ = static_cast<int>(std::floor(size.x() / cell_mm_)) + 1;
  rows_ = static_cast<int>(std::floor(size.y() / cell_mm_)) + 1;
  height_.assign(static_cast<std::size_t>(columns_) * rows_, kNothing);
  block_columns_ = (columns_ + kBlockCells - 1) / kBlockCells;
  block_max_.assign(static_cast<std::size_t>(block_columns_) * ((rows_ + kBlockCells - 1) / kBlockCells), kNothing);
}

PrintedHeightMap PrintedHeightMap::covering(const std::vector<LayerToolpaths>& layers,
                                            double cell_mm, double margin_mm) {
  BoundingBox3 box;
  for (const LayerToolpaths& layer : layers) {
    for (const ExtrusionPath& path : layer.paths) {
      for (const Vec3& point : path.points) box.extend(point);
    }
  }
  if (box.empty()) return PrintedHeightMap(Vec2(0, 0), Vec2(-1, -1), cell_mm);
  const Vec2 margin(margin_mm, margin_mm);
  return PrintedHeightMap(box.min.head<2>() - margin, box.max.head<2>() + margin, cell_mm);
}

template <typename Visit>
void PrintedHeightMap::for_each_span_near(const Vec3& from, const Vec3& to, double radius_mm,
                                          Visit visit) const {
  if (height_.empty()) return;
  const double reach = radius_mm + 0.5 * std::sqrt(2.0) * cell_mm_;
  const double length_xy = (to - from).head<2>().norm();
  // A level segment is one piece: its lowest and highest Z are the same everywhere.
  const int pieces = from.z() == to.z() ? 1 : std::max(1, static_cast<int>(std::ceil(length_xy / cell_mm_)));
  for (int piece = 0; piece < pieces; ++piece) {
    const Vec3 a = from + (to - from) * (static_cast<double>(piece) / pieces);
    const Vec3 b = from + (to - from) * (static_cast<double>(piece + 1) / pieces);
    const double low = std::min(a.z(), b.z());
    const double high = std::max(a.z(), b.z());
    const Vec2 a_local = a.head<2>() - origin_, b_local = b.head<2>() - origin_;
    const double y_lo = std::min(a_local.y(), b_local.y()) - reach;
    const double y_hi = std::max(a_local.y(), b_local.y()) + reach;
    const int row_begin = std::max(0, static_cast<int>(std::floor(y_lo / cell_mm_)));
    const int row_end = std::min(rows_ - 1, static_cast<int>(std::floor(y_hi / cell_mm_)));
    for (int row = row_begin; row <= row_end; ++row) {
      double x_lo, x_hi;
      if (!capsule_row(a_local, b_local, reach, (row + 0.5) * cell_mm_, x_lo, x_hi)) continue;
      // Cells whose centre (column + 0.5) * cell lies in [x_lo, x_hi].
      const int column_begin = std::max(0, static_cast<int>(std::ceil(x_lo / cell_mm_ - 0.5)));
      const int column_end = std::min(columns_ - 1, static_cast<int>(std::floor(x_hi / cell_mm_ - 0.5)));
      if (column_begin <= column_end) visit(row, column_begin, column_end, low, high);
    }
  }
}

void PrintedHeightMap::add_extrusion(const Vec3& from, const Vec3& to, double radius_mm) {
  if (height_.empty()) return;
  highest_ = std::max({highest_, from.z(), to.z()});
  if (std::max(from.z(), to.z()) < floor_z_) return;
  pending_.push_back({from, to, radius_mm});
}

void PrintedHeightMap::mark_pending() {
  for (const Bead& bead : pending_) {
    for_each_span_near(bead.from, bead.to, bead.radius_mm, [this](int row, int first, int last, double, double high) {
      double* cells = &height_[static_cast<std::size_t>(row) * columns_];
      for (int column = first; column <= last; ++column) cells[column] = std::max(cells[column], high);
      double* blocks = &block_max_[static_cast<std::size_t>(row / kBlockCells) * block_columns_];
      for (int block = first / kBlockCells; block <= last / kBlockCells; ++block)
        blocks[block] = std::max(blocks[block], high);
    });
  }
  pending_.clear();
}

double PrintedHeightMap::max_height_near(const Vec3& from, const Vec3& to, double radius_mm) {
  // Nothing printed is higher than the move's lower end: the highest Z anywhere is as good an
  // answer for a caller that only asks whether material rises above the move.
  if (highest_ <= std::min(from.z(), to.z()) + kToleranceMm) return highest_;
  mark_pending();
  double highest = kNothing;
  // The heights along the move do not matter here, only the cells near it: taken level, the
  // move is one piece, not one per cell of its length (each visiting its whole capsule).
  const Vec3 level_from(from.x(), from.y(), 0.0), level_to(to.x(), to.y(), 0.0);
  for_each_span_near(level_from, level_to, radius_mm, [this, &highest](int row, int first, int last, double, double) {
    const double* cells = &height_[static_cast<std::size_t>(row) * columns_];
    for (int column = first; column <= last; ++column) highest = std::max(highest, cells[column]);
  });
  return highest;
}

double PrintedHeightMap::max_height_around(const Vec3& from, const Vec3& to, double radius_mm) {
  if (highest_ <= std::min(from.z(), to.z()) + kToleranceMm) return highest_;
  if (height_.empty()) return kNothing;
  mark_pending();
  const double block_mm = kBlockCells * cell_mm_;
  const Vec2 lo = from.head<2>().cwiseMin(to.head<2>()) - Vec2::Constant(radius_mm) - origin_;
  const Vec2 hi = from.head<2>().cwiseMax(to.head<2>()) + Vec2::Constant(radius_mm) - origin_;
  const int block_rows = static_cast<int>(block_max_.size()) / block_columns_;
  const int c0 = std::max(0, static_cast<int>(std::floor(lo.x() / block_mm)));
  const int c1 = std::min(block_columns_ - 1, static_cast<int>(std::floor(hi.x() / block_mm)));
  const int r0 = std::max(0, static_cast<int>(std::floor(lo.y() / block_mm)));
  const int r1 = std::min(block_rows - 1, static_cast<int>(std::floor(hi.y() / block_mm)));
  double highest = kNothing;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) highest = std::max(highest, block_max_[static_cast<std::size_t>(r) * block_columns_ + c]);
  return highest;
}

bool PrintedHeightMap::move_stays_above(const Vec3& from, const Vec3& to, double radius_mm) {
  if (highest_ <= std::min(from.z(), to.z()) + kToleranceMm) return true;
  mark_pending();
  bool above = true;
  for_each_span_near(from, to, radius_mm, [this, &above](int row, int first, int last, double low, double) {
    const double* cells = &height_[static_cast<std::size_t>(row) * columns_];
    for (int column = first; column <= last; ++column)
      if (low < cells[column] - kToleranceMm) above = false;
  });
  return above;
}

}  // namespace nps
