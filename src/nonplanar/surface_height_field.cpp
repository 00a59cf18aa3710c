// Grid-indexed point-in-facet queries and toolpath projection with splits at facet edges.
#include "nonplanar_slicer/nonplanar/surface_height_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nps {
namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Squared distance from 'p' to segment a-b, and the closest point.
double segment_distance2(const Vec2& p, const Vec2& a, const Vec2& b, Vec2& closest) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  closest = a + t * d;
  return (p - closest).squaredNorm();
}

// Where segment p-q crosses segment a-b, as a parameter along p-q strictly inside (0, 1).
bool crossing(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b, double& t) {
  const Vec2 r = q - p, s = b - a;
  const double denominator = r.x() * s.y() - r.y() * s.x();
  if (std::abs(denominator) < 1e-18) return false;  // parallel: no single crossing
  const Vec2 ap = a - p;
  t = (ap.x() * s.y() - ap.y() * s.x()) / denominator;
  const double u = (ap.x() * r.y() - ap.y() * r.x()) / denominator;
  return t > 1e-9 && t < 1.0 - 1e-9 && u >= -1e-9 && u <= 1.0 + 1e-9;
}

}  // namespace

SurfaceHeightField::SurfaceHeightField(const TriangleMesh& mesh, const std::vector<int>& facets) {
  facets_.reserve(facets.size());
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  double area = 0.0;
  for (int index : facets) {
    const auto f = static_cast<std::size_t>(index);
    const Vec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
    const Vec3 n = mesh.facet_normals[f];
    if (n.z() <= 1e-9) continue;  // vertical facets have no height to give
    Facet facet{a.head<2>(), b.head<2>(), c.head<2>(), -n.x() / n.z(), -n.y() / n.z(), 0.0};
    facet.z0 = a.z() - facet.zx * a.x() - facet.zy * a.y();
    facets_.push_back(facet);
    for (const Vec3& v : {a, b, c}) {
      lo = lo.cwiseMin(v.head<2>());
      hi = hi.cwiseMax(v.head<2>());
    }
    area += std::abs(cross(facet.a, facet.b, facet.c)) / 2.0;
  }
  if (facets_.empty()) return;
  // About two facets per cell: queries stay short whatever the mesh's resolution.
  cell_mm_ = std::clamp(std::sqrt(2.0 * area / static_cast<double>(facets_.size())), 0.05, 20.0);
  origin_ = lo;
  nx_ = static_cast<std::size_t>(std::floor((hi.x() - lo.x()) / cell_mm_)) + 1;
  ny_ = static_cast<std::size_t>(std::floor((hi.y() - lo.y()) / cell_mm_)) + 1;
  // Two passes (count, then fill) give a compact CSR index.
  cell_start_.assign(nx_ * ny_ + 1, 0);
  auto for_cells = [&](const Facet& f, auto&& visit) {
    const int x0 = clamp_x(std::min({f.a.x(), f.b.x(), f.c.x()})), x1 = clamp_x(std::max({f.a.x(), f.b.x(), f.c.x()}));
    const int y0 = clamp_y(std::min({f.a.y(), f.b.y(), f.c.y()})), y1 = clamp_y(std::max({f.a.y(), f.b.y(), f.c.y()}));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) visit(cell_of(x, y));
  };
  for (const Facet& f : facets_) for_cells(f, [&](std::size_t cell) { ++cell_start_[cell + 1]; });
  for (std::size_t k = 0; k + 1 < cell_start_.size(); ++k) cell_start_[k + 1] += cell_start_[k];
  cell_entries_.resize(cell_start_.back());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < facets_.size(); ++i) {
    for_cells(facets_[i], [&](std::size_t cell) { cell_entries_[fill[cell]++] = static_cast<std::uint32_t>(i); });
  }
}

int SurfaceHeightField::clamp_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - origin_.x()) / cell_mm_)), 0, static_cast<int>(nx_) - 1);
}

int SurfaceHeightField::clamp_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - origin_.y()) / cell_mm_)), 0, static_cast<int>(ny_) - 1);
}

void SurfaceHeightField::gather(const Vec2& xy, int radius, std::vector<std::uint32_t>& out) const {
  const int cx = clamp_x(xy.x()), cy = clamp_y(xy.y());
  for (int y = std::max(0, cy - radius); y <= std::min(static_cast<int>(ny_) - 1, cy + radius); ++y) {
    for (int x = std::max(0, cx - radius); x <= std::min(static_cast<int>(nx_) - 1, cx + radius); ++x) {
      const std::size_t cell = cell_of(x, y);
      out.insert(out.end(), cell_entries_.begin() + cell_start_[cell], cell_entries_.begin() + cell_start_[cell + 1]);
    }
  }
}

template <typename Visit>
void SurfaceHeightField::for_cells_along(const Vec2& p, const Vec2& q, Visit visit) const {
  // Grid traversal (Amanatides and Woo): step to whichever cell border the segment meets next.
  int x = clamp_x(p.x()), y = clamp_y(p.y());
  const int end_x = clamp_x(q.x()), end_y = clamp_y(q.y());
  const Vec2 d = q - p;
  const int step_x = d.x() > 0 ? 1 : -1, step_y = d.y() > 0 ? 1 : -1;
  auto border_t = [&](double from, double delta, int cell, int step, double origin) {
    if (delta == 0.0) return std::numeric_limits<double>::infinity();
    const double border = origin + (cell + (step > 0 ? 1 : 0)) * cell_mm_;
    return (border - from) / delta;
  };
  double t_x = border_t(p.x(), d.x(), x, step_x, origin_.x());
  double t_y = border_t(p.y(), d.y(), y, step_y, origin_.y());
  const double dt_x = d.x() != 0.0 ? cell_mm_ / std::abs(d.x()) : INFINITY;
  const double dt_y = d.y() != 0.0 ? cell_mm_ / std::abs(d.y()) : INFINITY;
  visit(cell_of(x, y));
  const int limit = std::abs(end_x - x) + std::abs(end_y - y);
  for (int k = 0; k < limit; ++k) {
    if (t_x < t_y) {
      x += step_x;
      t_x += dt_x;
    } else {
      y += step_y;
      t_y += dt_y;
    }
    if (x < 0 || y < 0 || x >= static_cast<int>(nx_) || y >= static_cast<int>(ny_)) break;
    visit(cell_of(x, y));
  }
}

double SurfaceHeightField::height_at(const Vec2& xy) const {
  if (facets_.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<std::uint32_t> candidates;
  gather(xy, 0, candidates);
  // Inside or on the border of a facet (edges and vertices included): signed areas may be
  // zero. The tolerance is relative to the facet's size.
  double best = -INFINITY;
  for (std::uint32_t i : candidates) {
    const Facet& f = facets_[i];
    const double full = cross(f.a, f.b, f.c);
    const double eps = 1e-9 * std::abs(full) + 1e-12;
    const double u = cross(f.a, f.b, xy), v = cross(f.b, f.c, xy), w = cross(f.c, f.a, xy);
    const bool inside = full > 0 ? (u >= -eps && v >= -eps && w >= -eps) : (u <= eps && v <= eps && w <= eps);
    if (inside) best = std::max(best, plane_z(f, xy));
  }
  if (best > -INFINITY) return best;
  // Just off the surface: the nearest point of the nearest facet nearby.
  for (int radius = 1; radius <= 3 && candidates.empty(); ++radius) gather(xy, radius, candidates);
  if (candidates.empty()) gather(xy, 3, candidates);
  double nearest = INFINITY;
  for (std::uint32_t i : candidates) {
    const Facet& f = facets_[i];
    for (const auto& [a, b] : {std::pair{f.a, f.b}, std::pair{f.b, f.c}, std::pair{f.c, f.a}}) {
      Vec2 closest;
      const double d = segment_distance2(xy, a, b, closest);
      if (d < nearest) {
        nearest = d;
        best = plane_z(f, closest);
      }
    }
  }
  return best > -INFINITY ? best : std::numeric_limits<double>::quiet_NaN();
}

std::vector<Vec3> SurfaceHeightField::project_path(const std::vector<Vec2>& xy, double depth_mm) const {
  std::vector<Vec3> out;
  if (xy.empty()) return out;
  out.reserve(xy.size() * 2);
  auto lifted = [&](const Vec2& p) { return Vec3(p.x(), p.y(), height_at(p) - depth_mm); };
  out.push_back(lifted(xy.front()));
  std::vector<std::uint32_t> candidates;
  std::vector<double> cuts;
  for (std::size_t i = 1; i < xy.size(); ++i) {
    const Vec2& p = xy[i - 1];
    const Vec2& q = xy[i];
    const double length = (q - p).norm();
    // The facets along the segment: those of every cell it passes through. A crossing with a
    // facet's edge lies in that facet's bounding box, whose cells all list the facet.
    candidates.clear();
    for_cells_along(p, q, [&](std::size_t cell) {
      candidates.insert(candidates.end(), cell_entries_.begin() + cell_start_[cell],
                        cell_entries_.begin() + cell_start_[cell + 1]);
    });
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    cuts.clear();
    double t;
    for (std::uint32_t c : candidates) {
      const Facet& f = facets_[c];
      if (crossing(p, q, f.a, f.b, t)) cuts.push_back(t);
      if (crossing(p, q, f.b, f.c, t)) cuts.push_back(t);
      if (crossing(p, q, f.c, f.a, t)) cuts.push_back(t);
    }
    std::sort(cuts.begin(), cuts.end());
    double last = 0.0;
    bool cut_pushed = false;
    for (double cut : cuts) {
      // Shared edges are met twice; points closer than a micrometre are one point.
      if ((cut - last) * length < 1e-3) continue;
      out.push_back(lifted(p + (q - p) * cut));
      last = cut;
      cut_pushed = true;
    }
    if (cut_pushed && (1.0 - last) * length < 1e-3) out.pop_back();
    out.push_back(lifted(q));
  }
  return out;
}

}  // namespace nps
