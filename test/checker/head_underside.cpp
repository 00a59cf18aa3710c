// Rasterises the head's solids into underside grids: each cell takes the lowest point of every triangle piece above any part of it.
#include "checker/head_underside.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace nps::check {
namespace {

using Polygon = std::vector<Vec3>;

// Keeps the part of 'in' with sign * (p[axis] - bound) >= 0 (Sutherland-Hodgman on a vertical
// plane: exact in 3D, so a vertical face keeps its whole height over the cell).
void clip(const Polygon& in, int axis, double bound, double sign, Polygon& out) {
  out.clear();
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = in[i];
    const Vec3& q = in[(i + 1) % n];
    const double dp = sign * (p[axis] - bound), dq = sign * (q[axis] - bound);
    if (dp >= 0.0) out.push_back(p);
    if ((dp >= 0.0) != (dq >= 0.0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
  }
}

struct Raster {
  UndersideGrid& g;
  Polygon a, b;

  void cell(int ix, int iy, float z, std::uint16_t part) {
    const std::size_t i = static_cast<std::size_t>(iy) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(ix);
    if (z < g.z[i]) {
      g.z[i] = z;
      g.part[i] = part;
    }
  }

  void triangle(const std::array<Vec3, 3>& t, std::uint16_t part) {
    const double eps = 1e-9;
    const Vec2 lo = t[0].head<2>().cwiseMin(t[1].head<2>()).cwiseMin(t[2].head<2>());
    const Vec2 hi = t[0].head<2>().cwiseMax(t[1].head<2>()).cwiseMax(t[2].head<2>());
    const int ix0 = std::max(0, static_cast<int>(std::floor((lo.x() - eps - g.origin.x()) / g.cell_mm.x())));
    const int iy0 = std::max(0, static_cast<int>(std::floor((lo.y() - eps - g.origin.y()) / g.cell_mm.y())));
    const int ix1 = std::min(g.nx - 1, static_cast<int>(std::floor((hi.x() + eps - g.origin.x()) / g.cell_mm.x())));
    const int iy1 = std::min(g.ny - 1, static_cast<int>(std::floor((hi.y() + eps - g.origin.y()) / g.cell_mm.y())));
    // A cell wholly inside a slanted triangle's shadow has its lowest point at one of its corners.
    const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
    const bool slanted = std::abs(n.z()) > 1e-12 * n.norm() && n.norm() > 0.0;
    const auto edge = [&](int k, const Vec2& p) {
      const Vec2 u = t[(k + 1) % 3].head<2>() - t[k].head<2>(), w = p - t[k].head<2>();
      return (u.x() * w.y() - u.y() * w.x()) * (n.z() > 0 ? 1.0 : -1.0);
    };
    const auto plane_z = [&](const Vec2& p) {
      return t[0].z() - (n.x() * (p.x() - t[0].x()) + n.y() * (p.y() - t[0].y())) / n.z();
    };
    const double z_min = std::min({t[0].z(), t[1].z(), t[2].z()});
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        // Lowest triangles go first (from_model sorts them): most cells are already lower.
        if (g.z[static_cast<std::size_t>(iy) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(ix)] <= z_min)
          continue;
        const Vec2 c0 = g.origin + Vec2(ix * g.cell_mm.x(), iy * g.cell_mm.y()), c1 = c0 + g.cell_mm;
        if (slanted) {
          const Vec2 corners[4] = {c0, Vec2(c1.x(), c0.y()), c1, Vec2(c0.x(), c1.y())};
          bool inside = true, outside = false;
          for (int k = 0; k < 3 && !outside; ++k) {
            int out = 0;
            for (const Vec2& c : corners) {
              const double e = edge(k, c);
              inside = inside && e > 0.0;
              out += e < -1e-9 * n.norm() ? 1 : 0;
            }
            outside = out == 4;  // the whole cell beyond one edge: nothing of the triangle over it
          }
          if (outside) continue;
          if (inside) {
            double z = plane_z(corners[0]);
            for (const Vec2& c : corners) z = std::min(z, plane_z(c));
            cell(ix, iy, static_cast<float>(z), part);
            continue;
          }
        }
        a.assign(t.begin(), t.end());
        clip(a, 0, c0.x() - eps, 1.0, b);
        clip(b, 0, c1.x() + eps, -1.0, a);
        clip(a, 1, c0.y() - eps, 1.0, b);
        clip(b, 1, c1.y() + eps, -1.0, a);
        if (a.empty()) continue;
        double z = a[0].z();
        for (const Vec3& p : a) z = std::min(z, p.z());
        cell(ix, iy, static_cast<float>(z), part);
      }
  }
};

void build_levels(UndersideGrid& g) {
  g.levels = {g.z};
  g.level_nx = {g.nx};
  g.level_ny = {g.ny};
  while (g.level_nx.back() > 1 || g.level_ny.back() > 1) {
    const int px = g.level_nx.back(), py = g.level_ny.back(), nx = (px + 3) / 4, ny = (py + 3) / 4;
    std::vector<float> next(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), UndersideGrid::kNone);
    const std::vector<float>& prev = g.levels.back();
    for (int y = 0; y < py; ++y)
      for (int x = 0; x < px; ++x) {
        float& m = next[static_cast<std::size_t>(y / 4) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x / 4)];
        m = std::min(m, prev[static_cast<std::size_t>(y) * static_cast<std::size_t>(px) + static_cast<std::size_t>(x)]);
      }
    g.levels.push_back(std::move(next));
    g.level_nx.push_back(nx);
    g.level_ny.push_back(ny);
  }
}

}  // namespace

bool UndersideGrid::cell_of(const Vec2& p, int& ix, int& iy) const {
  const double fx = std::floor((p.x() - origin.x()) / cell_mm.x()), fy = std::floor((p.y() - origin.y()) / cell_mm.y());
  if (!(fx >= 0 && fy >= 0 && fx < nx && fy < ny)) return false;
  ix = static_cast<int>(fx);
  iy = static_cast<int>(fy);
  return true;
}

float UndersideGrid::lowest_in(const Vec2& lo, const Vec2& hi) const {
  const int ix0 = std::max(0, static_cast<int>(std::floor((lo.x() - origin.x()) / cell_mm.x())));
  const int iy0 = std::max(0, static_cast<int>(std::floor((lo.y() - origin.y()) / cell_mm.y())));
  const double fx1 = std::floor((hi.x() - origin.x()) / cell_mm.x()), fy1 = std::floor((hi.y() - origin.y()) / cell_mm.y());
  if (fx1 < 0 || fy1 < 0 || ix0 >= nx || iy0 >= ny) return kNone;
  const int ix1 = std::min(nx - 1, static_cast<int>(fx1)), iy1 = std::min(ny - 1, static_cast<int>(fy1));
  if (ix1 < ix0 || iy1 < iy0) return kNone;
  // The level whose blocks are at least as wide as the rectangle: at most 2 x 2 of them.
  const int span = std::max(ix1 - ix0, iy1 - iy0) + 1;
  std::size_t k = 0;
  while (k + 1 < levels.size() && (1 << (2 * k)) < span) ++k;
  const int shift = static_cast<int>(2 * k);
  float m = kNone;
  for (int by = iy0 >> shift; by <= iy1 >> shift; ++by)
    for (int bx = ix0 >> shift; bx <= ix1 >> shift; ++bx)
      m = std::min(m, levels[k][static_cast<std::size_t>(by) * static_cast<std::size_t>(level_nx[k]) +
                                static_cast<std::size_t>(bx)]);
  return m;
}

HeadUnderside HeadUnderside::from_model(const HeadModel& head, double cell_mm, double bed_cell_mm) {
  if (!(cell_mm > 0.0 && bed_cell_mm > 0.0)) throw std::invalid_argument("underside cells must be wider than 0 mm");
  HeadUnderside u;
  u.left_out_ = head.left_out;
  std::map<std::pair<bool, bool>, std::vector<const HeadSolid*>> kinds;
  for (const HeadSolid& s : head.solids) kinds[{s.follows_x, s.follows_y}].push_back(&s);
  for (const auto& [kind, solids] : kinds) {
    UndersideGrid g;
    g.relative_x = kind.first;
    g.relative_y = kind.second;
    g.cell_mm = Vec2(g.relative_x ? cell_mm : bed_cell_mm, g.relative_y ? cell_mm : bed_cell_mm);
    Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const HeadSolid* s : solids)
      for (const auto& t : s->triangles)
        for (const Vec3& p : t) {
          lo = lo.cwiseMin(p.head<2>());
          hi = hi.cwiseMax(p.head<2>());
        }
    g.origin = lo - g.cell_mm;
    g.nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / g.cell_mm.x())) + 3;
    g.ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / g.cell_mm.y())) + 3;
    if (static_cast<double>(g.nx) * g.ny > 5.0e7)
      throw std::invalid_argument("the head's links span " + std::to_string(hi.x() - lo.x()) + " x " +
                                  std::to_string(hi.y() - lo.y()) + " mm: too large an underside grid");
    g.z.assign(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny), UndersideGrid::kNone);
    g.part.assign(g.z.size(), 0);
    std::vector<std::pair<const std::array<Vec3, 3>*, std::uint16_t>> order;
    for (const HeadSolid* s : solids) {
      const auto part = static_cast<std::uint16_t>(u.parts_.size());
      u.parts_.push_back(s->link);
      for (const auto& t : s->triangles) order.emplace_back(&t, part);
    }
    const auto low = [](const std::array<Vec3, 3>& t) { return std::min({t[0].z(), t[1].z(), t[2].z()}); };
    std::stable_sort(order.begin(), order.end(), [&](const auto& a, const auto& b) { return low(*a.first) < low(*b.first); });
    Raster r{g, {}, {}};
    for (const auto& [t, part] : order) r.triangle(*t, part);
    build_levels(g);
    u.lowest_ = std::min(u.lowest_, static_cast<double>(g.levels.back()[0]));
    u.grids_.push_back(std::move(g));
  }
  return u;
}

UndersidePoint HeadUnderside::at(const Vec2& offset, const Vec2& tip_xy) const {
  UndersidePoint best;
  for (const UndersideGrid& g : grids_) {
    int ix, iy;
    if (!g.cell_of(tip_xy + offset - g.shift(tip_xy), ix, iy)) continue;
    const std::size_t i = static_cast<std::size_t>(iy) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(ix);
    if (g.z[i] < best.z_mm) {
      best.z_mm = g.z[i];
      best.part = parts_[g.part[i]];
    }
  }
  return best;
}

}  // namespace nps::check
