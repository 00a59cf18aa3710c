// Branch and bound of the head underside over the material pyramid: a block is skipped when its highest cell cannot rise above the lowest underside over it.
#include "checker/head_contact.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace nps::check {
namespace {

struct Search {
  const HeightField& field;
  const UndersideGrid& grid;
  Vec3 tip;
  Vec2 shift;           // bed point - shift = grid coordinates
  Vec2 reach_lo, reach_hi;  // the grid's footprint on the bed
  double clearance, radius, min_penetration;
  HeadContact best;

  double floor_pen() const { return std::max(min_penetration, best.penetration_mm); }

  // The block's cell centres clipped to the footprint; false when they miss it.
  bool span(int level, int bx, int by, Vec2& lo, Vec2& hi) const {
    const GridFrame& f = field.frame();
    const int s = 1 << (2 * level);
    lo = f.centre(bx * s, by * s);
    hi = f.centre(std::min(f.nx - 1, bx * s + s - 1), std::min(f.ny - 1, by * s + s - 1));
    lo = lo.cwiseMax(reach_lo);
    hi = hi.cwiseMin(reach_hi);
    return lo.x() <= hi.x() && lo.y() <= hi.y();
  }

  // How deep the block's highest cell could be under the head anywhere over it.
  double bound(int level, int bx, int by) const {
    const float top = field.block_top(level, bx, by);
    if (top == HeightField::kEmpty) return -1e30;
    Vec2 lo, hi;
    if (!span(level, bx, by, lo, hi)) return -1e30;
    const float under = grid.lowest_in(lo - shift, hi - shift);
    if (under == UndersideGrid::kNone) return -1e30;
    return static_cast<double>(top) - tip.z() - static_cast<double>(under);
  }

  void leaf(int ix, int iy) {
    const GridFrame& f = field.frame();
    const std::size_t cell = f.index(ix, iy);
    const double dz = static_cast<double>(field.at(cell)) - tip.z();
    const Vec2 c = f.centre(ix, iy);
    if (dz <= clearance && (c - tip.head<2>()).norm() <= radius) return;  // the bead being laid
    int gx, gy;
    if (!grid.cell_of(c - shift, gx, gy)) return;
    const std::size_t g = static_cast<std::size_t>(gy) * static_cast<std::size_t>(grid.nx) + static_cast<std::size_t>(gx);
    const double penetration = dz - static_cast<double>(grid.z[g]);
    if (!(penetration > floor_pen())) return;
    best.hit = true;
    best.penetration_mm = penetration;
    best.point = Vec3(c.x(), c.y(), static_cast<double>(field.at(cell)));
    best.cell = cell;
    best.part = grid.part[g];
  }

  void descend(int level, int bx, int by) {
    if (level == 0) return leaf(bx, by);
    // Children deepest bound first, so the best contact prunes the rest early.
    std::array<std::pair<double, int>, 16> order;
    int n = 0;
    for (int y = by * 4; y < std::min(by * 4 + 4, field.level_ny(level - 1)); ++y)
      for (int x = bx * 4; x < std::min(bx * 4 + 4, field.level_nx(level - 1)); ++x) {
        const double b = bound(level - 1, x, y);
        if (b > floor_pen()) order[static_cast<std::size_t>(n++)] = {b, y * 65536 + x};
      }
    std::sort(order.begin(), order.begin() + n, [](const auto& a, const auto& b) { return a.first > b.first; });
    for (int i = 0; i < n; ++i) {
      const auto& [b, at] = order[static_cast<std::size_t>(i)];
      if (b <= floor_pen()) break;
      descend(level - 1, at % 65536, at / 65536);
    }
  }
};

}  // namespace

HeadContact deepest_under_head(const HeightField& field, const HeadUnderside& head, const Vec3& tip, const Cone& cone,
                               double min_penetration_mm) {
  HeadContact best;
  best.penetration_mm = 0.0;
  for (const UndersideGrid& grid : head.grids()) {
    const Vec2 shift = grid.shift(tip.head<2>());
    Search s{field, grid, tip, shift, grid.lo() + shift, grid.hi() + shift, cone.tip_clearance_mm,
             cone.tip_radius_mm, std::max(min_penetration_mm, best.penetration_mm), HeadContact{}};
    const int top = field.level_count() - 1;
    for (int by = 0; by < field.level_ny(top); ++by)
      for (int bx = 0; bx < field.level_nx(top); ++bx)
        if (s.bound(top, bx, by) > s.floor_pen()) s.descend(top, bx, by);
    if (s.best.hit) best = s.best;
  }
  return best;
}

}  // namespace nps::check
