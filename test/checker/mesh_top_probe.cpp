// Bins the upward facets of a mesh by their XY bounds so a top query tests only the few facets near it.
#include "checker/mesh_top_probe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nps::check {

MeshTopProbe::MeshTopProbe(const TriangleMesh& mesh, double bin_mm) : mesh_(mesh), bin_mm_(bin_mm) {
  const BoundingBox3 b = mesh.bounds();
  origin_ = b.min.head<2>();
  nx_ = static_cast<int>((b.max.x() - b.min.x()) / bin_mm) + 1;
  ny_ = static_cast<int>((b.max.y() - b.min.y()) / bin_mm) + 1;
  bins_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
  for (std::size_t f = 0; f < mesh.facet_count(); ++f) {
    if (mesh.facet_normals[f].z() <= 1e-9) continue;
    Vec2 lo = mesh.corner(f, 0).head<2>(), hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(mesh.corner(f, k).head<2>());
      hi = hi.cwiseMax(mesh.corner(f, k).head<2>());
    }
    const int x0 = std::max(0, static_cast<int>((lo.x() - origin_.x()) / bin_mm)),
              x1 = std::min(nx_ - 1, static_cast<int>((hi.x() - origin_.x()) / bin_mm));
    const int y0 = std::max(0, static_cast<int>((lo.y() - origin_.y()) / bin_mm)),
              y1 = std::min(ny_ - 1, static_cast<int>((hi.y() - origin_.y()) / bin_mm));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        bins_[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x)].push_back(f);
  }
}

double MeshTopProbe::top(const Vec2& xy) const {
  const int x = static_cast<int>(std::floor((xy.x() - origin_.x()) / bin_mm_)),
            y = static_cast<int>(std::floor((xy.y() - origin_.y()) / bin_mm_));
  double best = -std::numeric_limits<double>::infinity();
  if (x >= 0 && y >= 0 && x < nx_ && y < ny_)
    for (std::size_t f :
         bins_[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x)]) {
      const Vec3 a = mesh_.corner(f, 0), b = mesh_.corner(f, 1), c = mesh_.corner(f, 2);
      const auto edge = [&](const Vec3& o, const Vec3& u) {
        return (u.x() - o.x()) * (xy.y() - o.y()) - (u.y() - o.y()) * (xy.x() - o.x());
      };
      const double full = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
      if (std::abs(full) < 1e-14) continue;
      const double l0 = edge(b, c) / full, l1 = edge(c, a) / full, l2 = edge(a, b) / full;
      if (l0 < -1e-9 || l1 < -1e-9 || l2 < -1e-9) continue;
      best = std::max(best, l0 * a.z() + l1 * b.z() + l2 * c.z());
    }
  return std::isfinite(best) ? best : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace nps::check
