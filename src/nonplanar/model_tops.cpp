// ModelTops: upward facets bucketed by XY cell, looked up per point or per segment.
#include "model_tops.hpp"

#include <algorithm>
#include <cmath>

namespace nps {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

template <typename Visit>
void ModelTops::for_each_cell_of_each_facet(Visit visit) const {
  for (std::size_t id = 0; id < facets_.size(); ++id) {
    const Vec3 &a = corner(facets_[id], 0), &b = corner(facets_[id], 1), &c = corner(facets_[id], 2);
    const int x0 = clamp_x(std::min({a.x(), b.x(), c.x()})), x1 = clamp_x(std::max({a.x(), b.x(), c.x()}));
    const int y0 = clamp_y(std::min({a.y(), b.y(), c.y()})), y1 = clamp_y(std::max({a.y(), b.y(), c.y()}));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) visit(cell(x, y), static_cast<std::uint32_t>(id));
  }
}

int ModelTops::clamp_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - origin_.x()) / cell_mm_)), 0, nx_ - 1);
}
int ModelTops::clamp_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - origin_.y()) / cell_mm_)), 0, ny_ - 1);
}
int ModelTops::clamp_row(double grid_y) const { return std::clamp(static_cast<int>(std::floor(grid_y)), 0, ny_ - 1); }

ModelTops::ModelTops(const TriangleMesh& mesh) : vertices_(mesh.vertices) {
  const BoundingBox3 b = mesh.bounds();
  std::vector<std::size_t> up;
  for (std::size_t f = 0; f < mesh.facet_count(); ++f)
    if (mesh.facet_normals[f].z() > 1e-9) up.push_back(f);
  origin_ = b.min.head<2>();
  const Vec2 size = (b.max - b.min).head<2>();
  // About two facets per cell on an even mesh.
  cell_mm_ = std::max(0.25, std::sqrt(std::max(1e-6, size.x() * size.y()) / std::max<std::size_t>(1, up.size())) * 1.5);
  nx_ = std::max(1, static_cast<int>(std::ceil(size.x() / cell_mm_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(size.y() / cell_mm_)));
  facets_.reserve(up.size());
  for (std::size_t f : up) {
    Facet t;
    for (int k = 0; k < 3; ++k) t.corner[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(mesh.facets[f][static_cast<std::size_t>(k)]);
    const Vec3 &a = corner(t, 0), &b = corner(t, 1), &c = corner(t, 2);
    const double area = cross(a, b, c.head<2>());
    if (std::abs(area) < 1e-12) continue;  // vertical: no top of its own
    t.inverse_area = 1.0 / area;
    t.z_min = std::min({a.z(), b.z(), c.z()});
    t.z_max = std::max({a.z(), b.z(), c.z()});
    facets_.push_back(t);
  }
  // Each facet in every cell of its box, by a counting sort: one pass counts, one places.
  start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  z_range_.assign(static_cast<std::size_t>(nx_) * ny_, {kInf, -kInf});
  for_each_cell_of_each_facet([&](std::size_t c, std::uint32_t id) {
    ++start_[c + 1];
    std::pair<double, double>& r = z_range_[c];
    r = {std::min(r.first, facets_[id].z_min), std::max(r.second, facets_[id].z_max)};
  });
  for (std::size_t k = 1; k < start_.size(); ++k) start_[k] += start_[k - 1];
  entries_.resize(start_.back());
  std::vector<std::uint32_t> next(start_.begin(), start_.end() - 1);
  for_each_cell_of_each_facet([&](std::size_t c, std::uint32_t id) {
    const Facet& f = facets_[id];
    // Rounded outwards: the entry's range is never narrower than the facet's.
    entries_[next[c]++] = {std::nextafter(static_cast<float>(f.z_min), -std::numeric_limits<float>::infinity()),
                           std::nextafter(static_cast<float>(f.z_max), std::numeric_limits<float>::infinity()), id};
  });
}

double ModelTops::lowest_within(const Vec2& xy, double z_from, double z_to) const {
  const std::size_t k = cell(clamp_x(xy.x()), clamp_y(xy.y()));
  if (z_range_[k].second < z_from || z_range_[k].first > z_to) return kNaN;
  double best = z_to;
  bool found = false;
  for (std::uint32_t e = start_[k]; e < start_[k + 1]; ++e)
    found = lower_top(facets_[entries_[e].facet], xy, z_from, best) || found;
  return found ? best : kNaN;
}

double ModelTops::lowest_crossing(const std::vector<Crossing>& crossings, std::size_t& first, double t, const Vec2& xy,
                       double z_from, double z_to) const {
  while (first < crossings.size() && crossings[first].t_hi < t) ++first;
  double best = z_to;
  bool found = false;
  for (std::size_t k = first; k < crossings.size() && crossings[k].t_lo <= t; ++k)
    if (t <= crossings[k].t_hi) found = lower_top(facets_[crossings[k].facet], xy, z_from, best) || found;
  return found ? best : kNaN;
}

bool ModelTops::slab_crossings(const Vec2& a, const Vec2& b, double z_from, double z_to, std::vector<Crossing>& crossings,
                    double& t_lo, double& t_hi) const {
  crossings.clear();
  t_lo = kInf;
  t_hi = -kInf;
  // A facet in several cells along the segment is looked at once: the mark of this call.
  thread_local std::vector<std::uint32_t> seen;
  thread_local std::uint32_t mark = 0;
  if (seen.size() < facets_.size()) seen.resize(facets_.size(), 0);
  if (++mark == 0) {
    std::fill(seen.begin(), seen.end(), 0);
    mark = 1;
  }
  const double ax = (a.x() - origin_.x()) / cell_mm_, ay = (a.y() - origin_.y()) / cell_mm_;
  const double bx = (b.x() - origin_.x()) / cell_mm_, by = (b.y() - origin_.y()) / cell_mm_;
  // The cells the segment passes through, and those within a hair of it: a sample on a cell's
  // border may round into its neighbour.
  constexpr double kHair = 1e-6;
  const int row0 = clamp_row(std::min(ay, by) - kHair), row1 = clamp_row(std::max(ay, by) + kHair);
  for (int y = row0; y <= row1; ++y) {
    // The part of the segment in this row (the edge rows reach on: outside points clamp to them).
    const double lo = y == 0 ? -kInf : y - kHair, hi = y == ny_ - 1 ? kInf : y + 1.0 + kHair;
    double x0 = std::min(ax, bx), x1 = std::max(ax, bx);
    if (ay != by) {
      const double t0 = std::clamp((lo - ay) / (by - ay), 0.0, 1.0), t1 = std::clamp((hi - ay) / (by - ay), 0.0, 1.0);
      x0 = std::min(ax + t0 * (bx - ax), ax + t1 * (bx - ax));
      x1 = std::max(ax + t0 * (bx - ax), ax + t1 * (bx - ax));
    }
    const int c0 = std::clamp(static_cast<int>(std::floor(x0 - kHair)), 0, nx_ - 1);
    const int c1 = std::clamp(static_cast<int>(std::floor(x1 + kHair)), 0, nx_ - 1);
    for (int x = c0; x <= c1; ++x) {
      const std::size_t k = cell(x, y);
      if (z_range_[k].second < z_from || z_range_[k].first > z_to) continue;
      for (std::uint32_t e = start_[k]; e < start_[k + 1]; ++e) {
        const Entry& entry = entries_[e];
        if (entry.z_max < z_from || entry.z_min > z_to || seen[entry.facet] == mark) continue;
        seen[entry.facet] = mark;
        const std::uint32_t id = entry.facet;
        double lo, hi;
        if (!span_over(facets_[id], a, b, z_from, z_to, lo, hi)) continue;
        crossings.push_back({id, lo, hi});
        t_lo = std::min(t_lo, lo);
        t_hi = std::max(t_hi, hi);
      }
    }
  }
  std::sort(crossings.begin(), crossings.end(), [](const Crossing& p, const Crossing& q) { return p.t_lo < q.t_lo; });
  return t_lo <= t_hi;
}

bool ModelTops::lower_top(const Facet& f, const Vec2& xy, double z_from, double& best) const {
  if (f.z_max < z_from || f.z_min > best) return false;
  const Vec3 &a = corner(f, 0), &b = corner(f, 1), &c = corner(f, 2);
  const double l0 = cross(b, c, xy) * f.inverse_area, l1 = cross(c, a, xy) * f.inverse_area;
  const double l2 = 1.0 - l0 - l1;
  if (l0 < -1e-9 || l1 < -1e-9 || l2 < -1e-9) return false;
  const double z = l0 * a.z() + l1 * b.z() + l2 * c.z();
  if (z < z_from || z > best) return false;
  best = z;
  return true;
}

bool ModelTops::span_over(const Facet& f, const Vec2& a, const Vec2& b, double z_from, double z_to, double& lo,
                          double& hi) const {
  const Vec3 &fa = corner(f, 0), &fb = corner(f, 1), &fc = corner(f, 2);
  // The barycentric coordinates and the height are linear in t: each bound is one division. The
  // bounds are a little wider than lower_top's tests, never narrower.
  const double a0 = cross(fb, fc, a) * f.inverse_area, a1 = cross(fc, fa, a) * f.inverse_area;
  const double b0 = cross(fb, fc, b) * f.inverse_area, b1 = cross(fc, fa, b) * f.inverse_area;
  const double za = a0 * fa.z() + a1 * fb.z() + (1.0 - a0 - a1) * fc.z();
  const double zb = b0 * fa.z() + b1 * fb.z() + (1.0 - b0 - b1) * fc.z();
  lo = 0.0;
  hi = 1.0;
  // v(t) = va + t (vb - va) >= low
  const auto at_least = [&](double va, double vb, double low) {
    const double d = vb - va;
    if (std::abs(d) < 1e-15) {
      if (va < low) hi = -1.0;
      return;
    }
    const double t = (low - va) / d;
    if (d > 0.0) lo = std::max(lo, t);
    else hi = std::min(hi, t);
  };
  constexpr double kEdge = 1e-6, kHeight = 1e-7;
  at_least(a0, b0, -kEdge);
  at_least(a1, b1, -kEdge);
  at_least(1.0 - a0 - a1, 1.0 - b0 - b1, -kEdge);
  at_least(za, zb, z_from - kHeight);
  at_least(-za, -zb, -z_to - kHeight);
  // The samples' t are computed, not exact: a hair more each way.
  lo -= 1e-9;
  hi += 1e-9;
  return lo <= hi;
}

}  // namespace nps
