// PrintedHeightMap: a dense grid of the highest printed Z, marked and queried piece by piece.
#include "nonplanar_slicer/gcode/printed_height_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nps {

namespace {

constexpr double kNothing = -std::numeric_limits<double>::infinity();
// Positions are rounded to 1 µm before they reach the map; a move level with the bead top
// (what every planar layer does) must count as above it.
constexpr double kToleranceMm = 1e-6;

double distance_to_segment(const Vec2& point, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double length_sq = ab.squaredNorm();
  if (length_sq == 0.0) return (point - a).norm();
  const double t = std::clamp((point - a).dot(ab) / length_sq, 0.0, 1.0);
  return (point - (a + t * ab)).norm();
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
void PrintedHeightMap::for_each_cell_near(const Vec3& from, const Vec3& to, double radius_mm,
                                          Visit visit) const {
  if (height_.empty()) return;
  const double reach = radius_mm + 0.5 * std::sqrt(2.0) * cell_mm_;
  const double length_xy = (to - from).head<2>().norm();
  const int pieces = std::max(1, static_cast<int>(std::ceil(length_xy / cell_mm_)));
  for (int piece = 0; piece < pieces; ++piece) {
    const Vec3 a = from + (to - from) * (static_cast<double>(piece) / pieces);
    const Vec3 b = from + (to - from) * (static_cast<double>(piece + 1) / pieces);
    const double low = std::min(a.z(), b.z());
    const double high = std::max(a.z(), b.z());
    const Vec2 lo = a.head<2>().cwiseMin(b.head<2>()) - Vec2(reach, reach) - origin_;
    const Vec2 hi = a.head<2>().cwiseMax(b.head<2>()) + Vec2(reach, reach) - origin_;
    const int column_begin = std::max(0, static_cast<int>(std::floor(lo.x() / cell_mm_)));
    const int column_end = std::min(columns_ - 1, static_cast<int>(std::floor(hi.x() / cell_mm_)));
    const int row_begin = std::max(0, static_cast<int>(std::floor(lo.y() / cell_mm_)));
    const int row_end = std::min(rows_ - 1, static_cast<int>(std::floor(hi.y() / cell_mm_)));
    for (int row = row_begin; row <= row_end; ++row) {
      for (int column = column_begin; column <= column_end; ++column) {
        const Vec2 centre = origin_ + Vec2(column + 0.5, row + 0.5) * cell_mm_;
        if (distance_to_segment(centre, a.head<2>(), b.head<2>()) > reach) continue;
        visit(static_cast<std::size_t>(row) * columns_ + column, low, high);
      }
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
    for_each_cell_near(bead.from, bead.to, bead.radius_mm, [this](std::size_t cell, double, double high) {
      height_[cell] = std::max(height_[cell], high);
      const std::size_t block = (cell / columns_ / kBlockCells) * block_columns_ + (cell % columns_) / kBlockCells;
      block_max_[block] = std::max(block_max_[block], high);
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
  for_each_cell_near(from, to, radius_mm, [this, &highest](std::size_t cell, double, double) {
    highest = std::max(highest, height_[cell]);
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
  for_each_cell_near(from, to, radius_mm, [this, &above](std::size_t cell, double low, double) {
    if (low < height_[cell] - kToleranceMm) above = false;
  });
  return above;
}

}  // namespace nps
