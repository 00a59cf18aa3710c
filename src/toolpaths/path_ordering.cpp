// Greedy nearest-neighbour ordering with path reversal and seam placement.
#include "nonplanar_slicer/toolpaths/path_ordering.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nps {
namespace {

double distance2(const Point& a, const Point& b) {
  const double dx = static_cast<double>(a.X - b.X), dy = static_cast<double>(a.Y - b.Y);
  return dx * dx + dy * dy;
}

std::size_t nearest_vertex(const Polyline& loop, const Point& to) {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double d = distance2(loop[i], to);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

}  // namespace

std::size_t choose_seam(const Polyline& loop, const Point& position, const SeamOptions& seam) {
  switch (seam.position) {
    case SeamPosition::Nearest:
      return nearest_vertex(loop, position);
    case SeamPosition::Aligned:
      return nearest_vertex(loop, seam.aligned_reference);
    case SeamPosition::Rear: {
      std::size_t best = 0;
      for (std::size_t i = 1; i < loop.size(); ++i) {
        if (loop[i].Y > loop[best].Y || (loop[i].Y == loop[best].Y && loop[i].X < loop[best].X)) best = i;
      }
      return best;
    }
  }
  return 0;
}

void order_nearest(std::vector<PlanarPath>& paths, Point& position, const SeamOptions& seam) {
  std::vector<PlanarPath> ordered;
  ordered.reserve(paths.size());
  std::vector<bool> used(paths.size(), false);
  for (std::size_t step = 0; step < paths.size(); ++step) {
    std::size_t best = 0;
    bool reverse = false;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < paths.size(); ++i) {
      if (used[i] || paths[i].points.empty()) continue;
      const Polyline& p = paths[i].points;
      if (paths[i].closed) {
        const double d = distance2(p[choose_seam(p, position, seam)], position);
        if (d < best_d) { best_d = d; best = i; reverse = false; }
      } else {
        const double d_front = distance2(p.front(), position);
        const double d_back = distance2(p.back(), position);
        if (d_front < best_d) { best_d = d_front; best = i; reverse = false; }
        if (d_back < best_d) { best_d = d_back; best = i; reverse = true; }
      }
    }
    if (!std::isfinite(best_d)) break;
    used[best] = true;
    PlanarPath path = std::move(paths[best]);
    if (path.closed) {
      const std::size_t start = choose_seam(path.points, position, seam);
      std::rotate(path.points.begin(), path.points.begin() + static_cast<long>(start), path.points.end());
      path.points.push_back(path.points.front());
    } else if (reverse) {
      std::reverse(path.points.begin(), path.points.end());
    }
    position = path.points.back();
    ordered.push_back(std::move(path));
  }
  paths = std::move(ordered);
}

}  // namespace nps
