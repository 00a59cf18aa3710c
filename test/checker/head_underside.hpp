// The head's underside as grids of the lowest head height above the tip, rasterised conservatively from the URDF's solids.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "checker/urdf_head.hpp"

namespace nps::check {

// The lowest z above the tip of the links of one kind (those that follow the tip in x and in y,
// or one axis only, ...) over square-ish cells. A cell holds the lowest point of any solid over
// any part of it, so a lookup is never above the real underside (it may be below by up to the
// cell's width times the solid's slope). An axis the links follow is an offset from the tip;
// one they do not is a bed coordinate.
struct UndersideGrid {
  static constexpr float kNone = std::numeric_limits<float>::infinity();

  bool relative_x = true, relative_y = true;
  Vec2 origin = Vec2::Zero();  // corner of cell (0, 0)
  Vec2 cell_mm = Vec2::Constant(0.05);
  int nx = 0, ny = 0;
  std::vector<float> z;             // kNone where no link is
  std::vector<std::uint16_t> part;  // the link lowest there (index into HeadUnderside::parts)
  // levels[k] holds the minimum of 4^k x 4^k cells (levels[0] is z).
  std::vector<std::vector<float>> levels;
  std::vector<int> level_nx, level_ny;

  // The cell of point 'p' (grid coordinates), false outside the grid.
  bool cell_of(const Vec2& p, int& ix, int& iy) const;
  // The lowest underside over the rectangle lo..hi (grid coordinates); kNone where nothing is.
  float lowest_in(const Vec2& lo, const Vec2& hi) const;
  Vec2 lo() const { return origin; }
  Vec2 hi() const { return origin + Vec2(nx * cell_mm.x(), ny * cell_mm.y()); }
  // Where the grid's coordinates start for a tip at 'tip_xy': the tip in relative axes, 0 in the others.
  Vec2 shift(const Vec2& tip_xy) const {
    return Vec2(relative_x ? tip_xy.x() : 0.0, relative_y ? tip_xy.y() : 0.0);
  }
};

// What lies over one point: the head's lowest z there and which link.
struct UndersidePoint {
  double z_mm = std::numeric_limits<double>::infinity();  // +inf: nothing of the head
  std::string part;
};

class HeadUnderside {
 public:
  // Rasterises 'head' with cells of 'cell_mm' along the axes links follow the tip and of
  // 'bed_cell_mm' along those they stay put in.
  static HeadUnderside from_model(const HeadModel& head, double cell_mm = 0.05, double bed_cell_mm = 0.5);

  const std::vector<std::string>& parts() const { return parts_; }
  const std::vector<UndersideGrid>& grids() const { return grids_; }
  const std::vector<std::string>& left_out() const { return left_out_; }
  // The lowest z of the whole head above the tip (+inf when it has no solid).
  double lowest() const { return lowest_; }
  // The underside over bed point tip_xy + 'offset' for a tip at 'tip_xy' (the tip's place
  // matters for links that stay put in x or y).
  UndersidePoint at(const Vec2& offset, const Vec2& tip_xy) const;

 private:
  std::vector<std::string> parts_;
  std::vector<UndersideGrid> grids_;
  std::vector<std::string> left_out_;
  double lowest_ = std::numeric_limits<double>::infinity();
};

}  // namespace nps::check
