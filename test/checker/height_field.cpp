// Height field of material with a 4-ary max pyramid; the cone query is a branch and bound over the pyramid.
#include "checker/height_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace nps::check {

GridFrame GridFrame::covering(const Vec2& lo, const Vec2& hi, double margin_mm, double cell_mm) {
  if (!(cell_mm > 0.0)) throw std::invalid_argument("grid cell size must be > 0 mm, got " + std::to_string(cell_mm));
  if (!(lo.x() <= hi.x() && lo.y() <= hi.y())) throw std::invalid_argument("grid bounds are empty or not finite");
  GridFrame f;
  f.cell_mm = cell_mm;
  f.origin = lo - Vec2::Constant(margin_mm);
  const Vec2 span = hi - lo + Vec2::Constant(2.0 * margin_mm);
  f.nx = static_cast<int>(std::ceil(span.x() / cell_mm)) + 1;
  f.ny = static_cast<int>(std::ceil(span.y() / cell_mm)) + 1;
  if (static_cast<double>(f.nx) * f.ny > 2.0e8)
    throw std::invalid_argument("grid of " + std::to_string(f.nx) + " x " + std::to_string(f.ny) +
                                " cells is too large");
  return f;
}

void GridFrame::cell_range(const Vec2& lo, const Vec2& hi, int& ix0, int& iy0, int& ix1, int& iy1) const {
  ix0 = std::max(0, static_cast<int>(std::ceil((lo.x() - origin.x()) / cell_mm - 0.5)));
  iy0 = std::max(0, static_cast<int>(std::ceil((lo.y() - origin.y()) / cell_mm - 0.5)));
  ix1 = std::min(nx - 1, static_cast<int>(std::floor((hi.x() - origin.x()) / cell_mm - 0.5)));
  iy1 = std::min(ny - 1, static_cast<int>(std::floor((hi.y() - origin.y()) / cell_mm - 0.5)));
}

HeightField::HeightField(const GridFrame& frame) : frame_(frame) {
  int nx = frame.nx, ny = frame.ny;
  for (;;) {
    levels_.emplace_back(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), kEmpty);
    level_nx_.push_back(nx);
    level_ny_.push_back(ny);
    if (nx <= 4 && ny <= 4) break;
    nx = (nx + 3) / 4;
    ny = (ny + 3) / 4;
  }
}

bool HeightField::raise(int ix, int iy, double z) {
  const float value = static_cast<float>(z);
  float& cell = levels_[0][frame_.index(ix, iy)];
  if (value <= cell) return false;
  cell = value;
  highest_ = std::max(highest_, value);
  for (std::size_t k = 1; k < levels_.size(); ++k) {
    ix /= 4;
    iy /= 4;
    float& block = levels_[k][static_cast<std::size_t>(iy) * static_cast<std::size_t>(level_nx_[k]) +
                              static_cast<std::size_t>(ix)];
    if (value <= block) break;
    block = value;
  }
  return true;
}

void HeightField::assign(const std::vector<float>& z) {
  if (z.size() != levels_[0].size()) throw std::invalid_argument("height field assign: wrong cell count");
  levels_[0] = z;
  rebuild_above(0);
  highest_ = kEmpty;
  for (float v : levels_.back()) highest_ = std::max(highest_, v);
}

void HeightField::rebuild_above(int level) {
  for (std::size_t k = static_cast<std::size_t>(level) + 1; k < levels_.size(); ++k) {
    std::fill(levels_[k].begin(), levels_[k].end(), kEmpty);
    for (int y = 0; y < level_ny_[k - 1]; ++y)
      for (int x = 0; x < level_nx_[k - 1]; ++x) {
        const float v = levels_[k - 1][static_cast<std::size_t>(y) * static_cast<std::size_t>(level_nx_[k - 1]) +
                                       static_cast<std::size_t>(x)];
        float& block = levels_[k][static_cast<std::size_t>(y / 4) * static_cast<std::size_t>(level_nx_[k]) +
                                  static_cast<std::size_t>(x / 4)];
        block = std::max(block, v);
      }
  }
}

struct HeightField::Query {
  Vec3 tip;
  double tan_angle, height, tip_clearance, tip_radius, min_penetration;
  ConeContact best;
};

void HeightField::descend(Query& q, int level, int bx, int by) const {
  const std::size_t k = static_cast<std::size_t>(level);
  const float top =
      levels_[k][static_cast<std::size_t>(by) * static_cast<std::size_t>(level_nx_[k]) + static_cast<std::size_t>(bx)];
  if (top == kEmpty) return;
  const double dz = static_cast<double>(top) - q.tip.z();
  const double floor_pen = std::max(q.min_penetration, q.best.penetration_mm);
  if (dz <= floor_pen) return;
  const int span = 1 << (2 * level);
  const int ix0 = bx * span, iy0 = by * span;
  const int ix1 = std::min(frame_.nx - 1, ix0 + span - 1), iy1 = std::min(frame_.ny - 1, iy0 + span - 1);
  const Vec2 lo = frame_.centre(ix0, iy0), hi = frame_.centre(ix1, iy1);
  const Vec2 p = q.tip.head<2>();
  const Vec2 nearest = p.cwiseMax(lo).cwiseMin(hi);
  const double r_min = (nearest - p).norm();
  if (std::min(dz, q.height) - r_min * q.tan_angle <= floor_pen) return;
  const Vec2 far_corner((p.x() - lo.x() > hi.x() - p.x()) ? lo.x() : hi.x(),
                        (p.y() - lo.y() > hi.y() - p.y()) ? lo.y() : hi.y());
  if (dz <= q.tip_clearance && (far_corner - p).norm() <= q.tip_radius) return;  // all within the tip zone
  if (level == 0) {
    const double penetration = std::min(dz, q.height) - r_min * q.tan_angle;
    q.best.hit = true;
    q.best.penetration_mm = penetration;
    q.best.cell = frame_.index(bx, by);
    q.best.point = Vec3(lo.x(), lo.y(), static_cast<double>(top));
    return;
  }
  // Children in the order of their bound, deepest first, so the best contact prunes the rest early.
  std::array<std::pair<double, int>, 16> order;
  int n = 0;
  const int cx0 = bx * 4, cy0 = by * 4;
  const std::size_t c = k - 1;
  const int child_span = span / 4;
  for (int y = cy0; y < std::min(cy0 + 4, level_ny_[c]); ++y)
    for (int x = cx0; x < std::min(cx0 + 4, level_nx_[c]); ++x) {
      const float v = levels_[c][static_cast<std::size_t>(y) * static_cast<std::size_t>(level_nx_[c]) +
                                 static_cast<std::size_t>(x)];
      if (v == kEmpty) continue;
      const Vec2 clo = frame_.centre(x * child_span, y * child_span);
      const Vec2 chi = frame_.centre(std::min(frame_.nx - 1, (x + 1) * child_span - 1),
                                     std::min(frame_.ny - 1, (y + 1) * child_span - 1));
      const double r = (p.cwiseMax(clo).cwiseMin(chi) - p).norm();
      const double bound = std::min(static_cast<double>(v) - q.tip.z(), q.height) - r * q.tan_angle;
      if (bound > floor_pen) order[static_cast<std::size_t>(n++)] = {bound, y * 65536 + x};
    }
  std::sort(order.begin(), order.begin() + n, [](const auto& a, const auto& b) { return a.first > b.first; });
  for (int i = 0; i < n; ++i) {
    if (order[static_cast<std::size_t>(i)].first <= std::max(q.min_penetration, q.best.penetration_mm)) break;
    descend(q, level - 1, order[static_cast<std::size_t>(i)].second % 65536,
            order[static_cast<std::size_t>(i)].second / 65536);
  }
}

ConeContact HeightField::deepest_in_cone(const Vec3& tip, const Cone& cone, double min_penetration_mm) const {
  Query q;
  q.tip = tip;
  q.tan_angle = std::tan(cone.angle_deg * M_PI / 180.0);
  q.height = cone.height_mm;
  q.tip_clearance = cone.tip_clearance_mm;
  q.tip_radius = cone.tip_radius_mm;
  q.min_penetration = min_penetration_mm;
  const int top = static_cast<int>(levels_.size()) - 1;
  for (int by = 0; by < level_ny_.back(); ++by)
    for (int bx = 0; bx < level_nx_.back(); ++bx) descend(q, top, bx, by);
  return q.best;
}

}  // namespace nps::check
