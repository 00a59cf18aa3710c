// A height field of material (one top z per square cell) with a max pyramid, so cone queries skip blocks that cannot reach the cone.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "checker/check_options.hpp"
#include "nonplanar_slicer/geometry/point.hpp"

namespace nps::check {

// Square cells of 'cell_mm' from 'origin' (the corner of cell 0, 0); cell (ix, iy) is at
// index iy * nx + ix and its centre stands for it.
struct GridFrame {
  Vec2 origin = Vec2::Zero();
  double cell_mm = 0.1;
  int nx = 0, ny = 0;

  // The cells covering 'lo'..'hi' widened by 'margin_mm' on every side.
  static GridFrame covering(const Vec2& lo, const Vec2& hi, double margin_mm, double cell_mm);
  std::size_t cell_count() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix);
  }
  Vec2 centre(int ix, int iy) const { return origin + Vec2(ix + 0.5, iy + 0.5) * cell_mm; }
  Vec2 centre(std::size_t cell) const {
    return centre(static_cast<int>(cell % static_cast<std::size_t>(nx)),
                  static_cast<int>(cell / static_cast<std::size_t>(nx)));
  }
  double cell_area_mm2() const { return cell_mm * cell_mm; }
  // The cell range whose centres may lie in [lo, hi] (clamped to the grid; empty when lo > hi).
  void cell_range(const Vec2& lo, const Vec2& hi, int& ix0, int& iy0, int& ix1, int& iy1) const;
};

// The deepest material found inside a cone.
struct ConeContact {
  bool hit = false;
  double penetration_mm = 0.0;  // how far the material top (capped at the cone top) is above the cone's surface
  Vec3 point = Vec3::Zero();    // the cell centre at its material top
  std::size_t cell = 0;
};

class HeightField {
 public:
  static constexpr float kEmpty = -1e30f;

  explicit HeightField(const GridFrame& frame);
  const GridFrame& frame() const { return frame_; }
  float at(std::size_t cell) const { return levels_[0][cell]; }
  bool is_empty(std::size_t cell) const { return levels_[0][cell] == kEmpty; }
  // The highest material anywhere (kEmpty when none).
  float highest() const { return highest_; }
  // Raises cell (ix, iy) to 'z' when it is lower; true when it was raised.
  bool raise(int ix, int iy, double z);
  // Sets every cell at once from 'z' (one per cell, kEmpty for none) and rebuilds the pyramid.
  void assign(const std::vector<float>& z);

  // The deepest material inside 'cone' with its apex at 'tip' (contacts no deeper than
  // 'min_penetration_mm' are not hits). Prunes pyramid blocks whose maximum cannot reach it.
  ConeContact deepest_in_cone(const Vec3& tip, const Cone& cone, double min_penetration_mm) const;

  // The max pyramid, for other queries that prune by it: level 0 are the cells, a block of
  // level k covers 4^k x 4^k cells from cell (bx * 4^k, by * 4^k).
  int level_count() const { return static_cast<int>(levels_.size()); }
  int level_nx(int level) const { return level_nx_[static_cast<std::size_t>(level)]; }
  int level_ny(int level) const { return level_ny_[static_cast<std::size_t>(level)]; }
  float block_top(int level, int bx, int by) const {
    const auto k = static_cast<std::size_t>(level);
    return levels_[k][static_cast<std::size_t>(by) * static_cast<std::size_t>(level_nx_[k]) +
                      static_cast<std::size_t>(bx)];
  }

 private:
  struct Query;
  void descend(Query& q, int level, int bx, int by) const;
  void rebuild_above(int level);

  GridFrame frame_;
  // levels_[0] are the cells; levels_[k] holds the maximum of 4^k x 4^k cells.
  std::vector<std::vector<float>> levels_;
  std::vector<int> level_nx_, level_ny_;
  float highest_ = kEmpty;
};

}  // namespace nps::check
