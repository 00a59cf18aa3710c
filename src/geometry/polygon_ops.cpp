// Polygon operations over Clipper 6.4: booleans, offsets, clipping of polylines, simplification.
#include "nonplanar_slicer/geometry/polygon_ops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace nps {
namespace {

using namespace ClipperLib;

// Mitered corners keep perimeters parallel to sharp contours; the limit stops spikes.
constexpr double kMiterLimit = 3.0;

void add_outer(const PolyNode& node, ExPolygons& out);

void add_holes_children(const PolyNode& hole, ExPolygons& out) {
  for (const PolyNode* island : hole.Childs) add_outer(*island, out);
}

void add_outer(const PolyNode& node, ExPolygons& out) {
  ExPolygon expolygon;
  expolygon.contour = node.Contour;
  if (!Orientation(expolygon.contour)) ReversePath(expolygon.contour);
  for (const PolyNode* hole : node.Childs) {
    Polygon path = hole->Contour;
    if (Orientation(path)) ReversePath(path);
    expolygon.holes.push_back(std::move(path));
  }
  out.push_back(std::move(expolygon));
  for (const PolyNode* hole : node.Childs) add_holes_children(*hole, out);
}

ExPolygons from_tree(const PolyTree& tree) {
  ExPolygons out;
  for (const PolyNode* node : tree.Childs) add_outer(*node, out);
  return out;
}

ExPolygons boolean_ex(ClipType type, const Polygons& subject, const Polygons& clip,
                      PolyFillType fill = pftNonZero) {
  Clipper clipper;
  clipper.AddPaths(subject, ptSubject, true);
  clipper.AddPaths(clip, ptClip, true);
  PolyTree tree;
  clipper.Execute(type, tree, fill, fill);
  return from_tree(tree);
}

double point_segment_distance2(const Point& p, const Point& a, const Point& b) {
  const double dx = static_cast<double>(b.X - a.X), dy = static_cast<double>(b.Y - a.Y);
  const double px = static_cast<double>(p.X - a.X), py = static_cast<double>(p.Y - a.Y);
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? (px * dx + py * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = px - t * dx, ey = py - t * dy;
  return ex * ex + ey * ey;
}

// Iterative Douglas-Peucker over 'n' points: which to keep so every dropped point lies within
// sqrt(tolerance2) of the kept path. 'distance2(i, a, b)' is point i's squared distance to the
// segment from point a to point b.
template <typename Distance2>
std::vector<bool> douglas_peucker(std::size_t n, double tolerance2, Distance2 distance2) {
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [first, last] = stack.back();
    stack.pop_back();
    double worst = -1.0;
    std::size_t worst_index = first;
    for (std::size_t i = first + 1; i < last; ++i) {
      const double d = distance2(i, first, last);
      if (d > worst) {
        worst = d;
        worst_index = i;
      }
    }
    if (worst > tolerance2) {
      keep[worst_index] = true;
      stack.emplace_back(first, worst_index);
      stack.emplace_back(worst_index, last);
    }
  }
  return keep;
}

}  // namespace

Polygons to_polygons(const ExPolygon& expolygon) {
  Polygons out;
  out.reserve(1 + expolygon.holes.size());
  out.push_back(expolygon.contour);
  out.insert(out.end(), expolygon.holes.begin(), expolygon.holes.end());
  return out;
}

Polygons to_polygons(const ExPolygons& expolygons) {
  Polygons out;
  for (const ExPolygon& e : expolygons) {
    out.push_back(e.contour);
    out.insert(out.end(), e.holes.begin(), e.holes.end());
  }
  return out;
}

ExPolygons union_ex(const Polygons& subject) { return boolean_ex(ctUnion, subject, {}); }
ExPolygons union_ex(const ExPolygons& subject) { return union_ex(to_polygons(subject)); }

ExPolygons union_ex(const ExPolygons& a, const ExPolygons& b) {
  return boolean_ex(ctUnion, to_polygons(a), to_polygons(b));
}

ExPolygons diff_ex(const ExPolygons& subject, const ExPolygons& clip) {
  return boolean_ex(ctDifference, to_polygons(subject), to_polygons(clip));
}

ExPolygons intersection_ex(const ExPolygons& subject, const ExPolygons& clip) {
  return boolean_ex(ctIntersection, to_polygons(subject), to_polygons(clip));
}

ExPolygons union_even_odd_ex(const Polygons& loops) {
  return boolean_ex(ctUnion, loops, {}, pftEvenOdd);
}

Polygons offset(const ExPolygons& expolygons, coord_t delta) {
  ClipperOffset clipper_offset(kMiterLimit);
  clipper_offset.AddPaths(to_polygons(expolygons), jtMiter, etClosedPolygon);
  Polygons out;
  clipper_offset.Execute(out, static_cast<double>(delta));
  return out;
}

ExPolygons offset_ex(const ExPolygons& expolygons, coord_t delta) {
  ClipperOffset clipper_offset(kMiterLimit);
  clipper_offset.AddPaths(to_polygons(expolygons), jtMiter, etClosedPolygon);
  PolyTree tree;
  clipper_offset.Execute(tree, static_cast<double>(delta));
  return from_tree(tree);
}

ExPolygons opening_ex(const ExPolygons& expolygons, coord_t shrink, coord_t grow) {
  return offset_ex(offset_ex(expolygons, -shrink), grow);
}

Polylines intersection_pl(const Polylines& polylines, const ExPolygons& clip) {
  Clipper clipper;
  clipper.AddPaths(polylines, ptSubject, false);
  clipper.AddPaths(to_polygons(clip), ptClip, true);
  PolyTree tree;
  clipper.Execute(ctIntersection, tree, pftNonZero, pftNonZero);
  Polylines out;
  OpenPathsFromPolyTree(tree, out);
  return out;
}

double area_mm2(const Polygon& polygon) { return Area(polygon) / (kUnitsPerMm * kUnitsPerMm); }

double area_mm2(const ExPolygon& expolygon) {
  double a = std::abs(area_mm2(expolygon.contour));
  for (const Polygon& hole : expolygon.holes) a -= std::abs(area_mm2(hole));
  return a;
}

double area_mm2(const ExPolygons& expolygons) {
  double a = 0.0;
  for (const ExPolygon& e : expolygons) a += area_mm2(e);
  return a;
}

bool contains(const ExPolygon& expolygon, const Point& point) {
  if (PointInPolygon(point, expolygon.contour) == 0) return false;
  for (const Polygon& hole : expolygon.holes) {
    if (PointInPolygon(point, hole) == 1) return false;  // strictly inside a hole
  }
  return true;
}

bool contains(const ExPolygons& expolygons, const Point& point) {
  return std::any_of(expolygons.begin(), expolygons.end(),
                     [&](const ExPolygon& e) { return contains(e, point); });
}

double distance_to_boundary(const ExPolygons& expolygons, const Point& point) {
  double best = std::numeric_limits<double>::infinity();
  for (const Polygon& loop : to_polygons(expolygons)) {
    for (std::size_t i = 0; i < loop.size(); ++i) {
      best = std::min(best, point_segment_distance2(point, loop[i], loop[(i + 1) % loop.size()]));
    }
  }
  return std::sqrt(best);
}

Polygon convex_hull(Polygon points) {
  // Andrew's monotone chain.
  std::sort(points.begin(), points.end(), [](const Point& a, const Point& b) {
    return a.X < b.X || (a.X == b.X && a.Y < b.Y);
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  auto cross = [](const Point& o, const Point& a, const Point& b) {
    return static_cast<double>(a.X - o.X) * static_cast<double>(b.Y - o.Y) -
           static_cast<double>(a.Y - o.Y) * static_cast<double>(b.X - o.X);
  };
  Polygon hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

Polyline simplify_polyline(const Polyline& polyline, coord_t tolerance) {
  if (polyline.size() < 3) return polyline;
  const double tolerance2 = static_cast<double>(tolerance) * static_cast<double>(tolerance);
  const std::vector<bool> keep = douglas_peucker(polyline.size(), tolerance2, [&](std::size_t i, std::size_t a, std::size_t b) {
    return point_segment_distance2(polyline[i], polyline[a], polyline[b]);
  });
  Polyline out;
  for (std::size_t i = 0; i < polyline.size(); ++i) {
    if (keep[i]) out.push_back(polyline[i]);
  }
  return out;
}

Polygon simplify_polygon(const Polygon& polygon, coord_t tolerance) {
  if (polygon.size() < 4) return polygon;
  // Split the loop at its first point and at the point farthest from it, so both halves keep
  // their shape; then simplify each half as a polyline.
  std::size_t far = 0;
  double far_d = -1.0;
  for (std::size_t i = 1; i < polygon.size(); ++i) {
    const double dx = static_cast<double>(polygon[i].X - polygon[0].X);
    const double dy = static_cast<double>(polygon[i].Y - polygon[0].Y);
    if (dx * dx + dy * dy > far_d) {
      far_d = dx * dx + dy * dy;
      far = i;
    }
  }
  Polyline first(polygon.begin(), polygon.begin() + static_cast<long>(far) + 1);
  Polyline second(polygon.begin() + static_cast<long>(far), polygon.end());
  second.push_back(polygon.front());
  Polyline a = simplify_polyline(first, tolerance);
  Polyline b = simplify_polyline(second, tolerance);
  Polygon out(a.begin(), a.end());
  out.insert(out.end(), b.begin() + 1, b.end() - 1);
  if (out.size() < 3) return polygon;
  return out;
}

std::vector<Vec3> simplify_path_3d(const std::vector<Vec3>& path, double tolerance_mm) {
  if (path.size() < 3) return path;
  const std::vector<bool> keep =
      douglas_peucker(path.size(), tolerance_mm * tolerance_mm, [&](std::size_t i, std::size_t a, std::size_t b) {
        const Vec3 d = path[b] - path[a];
        const double len2 = d.squaredNorm();
        const double t = len2 > 0.0 ? std::clamp((path[i] - path[a]).dot(d) / len2, 0.0, 1.0) : 0.0;
        return (path[i] - (path[a] + t * d)).squaredNorm();
      });
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (keep[i]) out.push_back(path[i]);
  }
  return out;
}

ExPolygons simplify_ex(const ExPolygons& expolygons, coord_t tolerance) {
  Polygons loops;
  for (const Polygon& loop : to_polygons(expolygons)) {
    Polygon simple = simplify_polygon(loop, tolerance);
    if (simple.size() >= 3) loops.push_back(std::move(simple));
  }
  return union_ex(loops);
}

namespace {

struct Box {
  Point min{std::numeric_limits<coord_t>::max(), std::numeric_limits<coord_t>::max()};
  Point max{std::numeric_limits<coord_t>::min(), std::numeric_limits<coord_t>::min()};
  void extend(const Polygon& loop) {
    for (const Point& p : loop) {
      min.X = std::min(min.X, p.X);
      min.Y = std::min(min.Y, p.Y);
      max.X = std::max(max.X, p.X);
      max.Y = std::max(max.Y, p.Y);
    }
  }
};

}  // namespace

ExPolygons islands_near(const ExPolygons& expolygons, const ExPolygons& near, coord_t margin) {
  Box around;
  for (const ExPolygon& e : near) around.extend(e.contour);  // holes lie inside the contour
  ExPolygons kept;
  for (const ExPolygon& e : expolygons) {
    Box box;
    box.extend(e.contour);
    if (box.max.X + margin < around.min.X || box.min.X - margin > around.max.X || box.max.Y + margin < around.min.Y ||
        box.min.Y - margin > around.max.Y)
      continue;
    kept.push_back(e);
  }
  return kept;
}

double length_mm(const Polyline& polyline, bool closed) {
  double length = 0.0;
  const std::size_t n = polyline.size();
  if (n < 2) return 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    length += std::hypot(static_cast<double>(polyline[i + 1].X - polyline[i].X),
                         static_cast<double>(polyline[i + 1].Y - polyline[i].Y));
  }
  if (closed) {
    length += std::hypot(static_cast<double>(polyline[0].X - polyline[n - 1].X),
                         static_cast<double>(polyline[0].Y - polyline[n - 1].Y));
  }
  return length / kUnitsPerMm;
}

}  // namespace nps
