// Infill generation: parallel lines clipped to the area, zig-zag links, concentric offsets.
#include "nonplanar_slicer/toolpaths/infill.hpp"

#include <algorithm>
#include <cmath>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/toolpaths/lattice_infill.hpp"

namespace nps {
namespace {

struct Rotation {
  double c, s;
  explicit Rotation(double angle_rad) : c(std::cos(angle_rad)), s(std::sin(angle_rad)) {}
  Point apply(double x, double y) const {
    return Point(static_cast<coord_t>(std::llround(c * x - s * y)),
                 static_cast<coord_t>(std::llround(s * x + c * y)));
  }
  // The inverse rotation, into the frame where the lines are vertical.
  Vec2 unapply(const Point& p) const {
    const double x = static_cast<double>(p.X), y = static_cast<double>(p.Y);
    return Vec2(c * x + s * y, -s * x + c * y);
  }
};

// Lines parallel to 'angle_deg' across the area, 'spacing' apart; each comes out of the clip
// as one or more pieces. Lines sit on a global grid so neighbouring layers and islands align.
Polylines parallel_lines(const ExPolygons& area, double angle_deg, coord_t spacing) {
  // Lines along direction angle_deg: in the rotated frame (rotated by angle - 90) they run
  // along the y axis at x = k * spacing.
  const Rotation rotation((angle_deg - 90.0) * M_PI / 180.0);
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const ExPolygon& e : area) {
    for (const Point& p : e.contour) {
      const Vec2 q = rotation.unapply(p);
      min_x = std::min(min_x, q.x());
      max_x = std::max(max_x, q.x());
      min_y = std::min(min_y, q.y());
      max_y = std::max(max_y, q.y());
    }
  }
  Polylines lines;
  if (!(min_x <= max_x) || spacing <= 0) return lines;
  const double step = static_cast<double>(spacing);
  // Offset the grid by half a spacing so a line never runs exactly along an axis-aligned wall.
  const long first = static_cast<long>(std::ceil((min_x - step / 2) / step));
  const long last = static_cast<long>(std::floor((max_x - step / 2) / step));
  for (long k = first; k <= last; ++k) {
    const double x = step / 2 + static_cast<double>(k) * step;
    lines.push_back({rotation.apply(x, min_y - step), rotation.apply(x, max_y + step)});
  }
  Polylines clipped = intersection_pl(lines, area);
  // Clipper gives pieces in no set order or direction: sort them along the grid and point
  // them all the same way, so zig-zag linking sees neighbours next to each other.
  std::vector<std::pair<Vec2, Polyline>> keyed;
  keyed.reserve(clipped.size());
  for (Polyline& piece : clipped) {
    if (piece.size() < 2) continue;
    Vec2 a = rotation.unapply(piece.front()), b = rotation.unapply(piece.back());
    if (a.y() > b.y()) {
      std::reverse(piece.begin(), piece.end());
      std::swap(a, b);
    }
    keyed.emplace_back(Vec2(std::round(a.x() / step), a.y()), std::move(piece));
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& l, const auto& r) {
    return l.first.x() < r.first.x() || (l.first.x() == r.first.x() && l.first.y() < r.first.y());
  });
  Polylines out;
  out.reserve(keyed.size());
  for (auto& k : keyed) out.push_back(std::move(k.second));
  return out;
}

// The pieces of an area, each with its bounding box. A link inside the area lies inside one
// piece, so only the pieces whose box holds both its ends are clipped against: a support layer
// of a busy part has thousands of pieces, and clipping every link against all of them took
// minutes (assimp's spider with support).
class AreaPieces {
 public:
  explicit AreaPieces(const ExPolygons& area) {
    for (const ExPolygon& e : area) {
      Box box{e.contour.empty() ? Point() : e.contour.front(), e.contour.empty() ? Point() : e.contour.front()};
      for (const Point& p : e.contour) {
        box.lo = Point(std::min(box.lo.X, p.X), std::min(box.lo.Y, p.Y));
        box.hi = Point(std::max(box.hi.X, p.X), std::max(box.hi.Y, p.Y));
      }
      boxes_.push_back(box);
      pieces_.push_back({e});
    }
  }

  // True when the straight link from 'a' to 'b' runs inside the area along its whole length.
  bool holds_link(const Point& a, const Point& b) const {
    const double full = std::hypot(static_cast<double>(a.X - b.X), static_cast<double>(a.Y - b.Y));
    for (std::size_t k = 0; k < pieces_.size(); ++k) {
      if (!boxes_[k].holds(a) || !boxes_[k].holds(b)) continue;
      double kept = 0.0;
      for (const Polyline& piece : intersection_pl({{a, b}}, pieces_[k])) kept += length_mm(piece, false) * kUnitsPerMm;
      if (kept >= full - 2.0) return true;
    }
    return false;
  }

 private:
  struct Box {
    Point lo, hi;
    bool holds(const Point& p) const { return p.X >= lo.X && p.X <= hi.X && p.Y >= lo.Y && p.Y <= hi.Y; }
  };
  std::vector<Box> boxes_;
  std::vector<ExPolygons> pieces_;
};

// Joins neighbouring lines into zig-zags: each next line runs the other way, and the short link
// between the end of one and the start of the next is printed when it stays in the area.
Polylines zig_zag(Polylines lines, const AreaPieces& area, coord_t spacing) {
  Polylines out;
  std::vector<bool> used(lines.size(), false);
  const double max_link = 1.5 * static_cast<double>(spacing);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    Polyline chain = lines[i];
    bool forward = true;
    for (std::size_t j = i + 1; j < lines.size(); ++j) {
      if (used[j]) continue;
      Polyline next = lines[j];
      if (forward) std::reverse(next.begin(), next.end());
      const Point& from = chain.back();
      const Point& to = next.front();
      const double d = std::hypot(static_cast<double>(from.X - to.X),
                                  static_cast<double>(from.Y - to.Y));
      if (d > max_link) continue;
      if (!area.holds_link(from, to)) continue;
      used[j] = true;
      chain.insert(chain.end(), next.begin(), next.end());
      forward = !forward;
    }
    out.push_back(std::move(chain));
  }
  return out;
}

double distance(const Point& a, const Point& b) {
  return std::hypot(static_cast<double>(a.X - b.X), static_cast<double>(a.Y - b.Y));
}

// Joins pieces of a pattern cut by the area's edge into longer chains: from the end of each
// chain, on to the nearest end of a piece not yet used, when that link is at most 'max_link'
// long and runs inside 'area' (along the edge, where the pieces were cut). Fewer pieces are
// fewer travels and retractions.
Polylines chain_pieces(Polylines pieces, const AreaPieces& area, double max_link) {
  Polylines chains;
  std::vector<bool> used(pieces.size(), false);
  for (std::size_t start = 0; start < pieces.size(); ++start) {
    if (used[start] || pieces[start].size() < 2) continue;
    used[start] = true;
    Polyline chain = std::move(pieces[start]);
    for (;;) {
      std::size_t best = pieces.size();
      bool reversed = false;
      double best_distance = max_link;
      for (std::size_t j = 0; j < pieces.size(); ++j) {
        if (used[j] || pieces[j].size() < 2) continue;
        const double to_front = distance(chain.back(), pieces[j].front());
        const double to_back = distance(chain.back(), pieces[j].back());
        if (std::min(to_front, to_back) <= best_distance) {
          best_distance = std::min(to_front, to_back);
          best = j;
          reversed = to_back < to_front;
        }
      }
      if (best == pieces.size()) break;
      Polyline& next = pieces[best];
      if (reversed) std::reverse(next.begin(), next.end());
      if (!area.holds_link(chain.back(), next.front())) break;
      used[best] = true;
      chain.insert(chain.end(), next.begin(), next.end());
    }
    chains.push_back(std::move(chain));
  }
  return chains;
}

}  // namespace

FillPaths fill_area(const ExPolygons& area, const FillOptions& options) {
  FillPaths result;
  if (area.empty() || options.density <= 0.0) return result;
  const double density = std::min(options.density, 1.0);
  const auto spacing = static_cast<coord_t>(std::llround(static_cast<double>(options.spacing) / density));
  // Lines end half a line short of the area's edge, so their rounded ends and the links along
  // the edge fill it without spilling over: the extruded volume matches the area.
  const ExPolygons inner = offset_ex(area, -options.spacing / 2);
  switch (options.pattern) {
    case InfillPattern::Rectilinear:
      // Links run along the edge of 'inner', inside 'area'.
      result.lines = zig_zag(parallel_lines(inner, options.angle_deg, spacing), AreaPieces(area), spacing);
      break;
    case InfillPattern::Grid: {
      // Two crossing directions each layer: each carries half the material.
      const coord_t grid_spacing = 2 * spacing;
      for (double angle : {options.angle_deg, options.angle_deg + 90.0}) {
        Polylines lines = parallel_lines(inner, angle, grid_spacing);
        result.lines.insert(result.lines.end(), lines.begin(), lines.end());
      }
      break;
    }
    case InfillPattern::Gyroid:
    case InfillPattern::Honeycomb: {
      // The lattice is cut to 'inner', but the density is of the whole area: the band between
      // them gets its share on the lines inside (a thin area would otherwise lose most of it).
      const double inner_area = area_mm2(inner);
      if (inner_area <= 0.0) break;
      const double lattice_density = std::min(1.0, density * area_mm2(area) / inner_area);
      // Gyroid pieces end where the edge cut them, next to the next piece: they are chained,
      // with links of at most five solid lines (longer ones, at low density, would add more
      // material along the edge than the density allows). Honeycomb pieces meet the zig-zags
      // inside, not at their ends: they stay as they are.
      const double max_link = std::min(1.5 * static_cast<double>(spacing), 5.0 * static_cast<double>(options.spacing));
      result.lines = options.pattern == InfillPattern::Gyroid
                         ? chain_pieces(gyroid_lines(inner, options.z_mm, lattice_density, options.spacing, options.angle_deg),
                                        AreaPieces(area), max_link)
                         : honeycomb_lines(inner, lattice_density, options.spacing, options.angle_deg);
      break;
    }
    case InfillPattern::Concentric: {
      // Rings half a (density) spacing in from the edge, then a spacing apart: the band each
      // ring stands for is then one spacing wide, so the density holds up to the edge.
      ExPolygons ring = offset_ex(area, -spacing / 2);
      while (!ring.empty()) {
        for (const ExPolygon& e : ring) {
          result.loops.push_back(e.contour);
          result.loops.insert(result.loops.end(), e.holes.begin(), e.holes.end());
        }
        ring = offset_ex(ring, -spacing);
      }
      break;
    }
  }
  return result;
}

}  // namespace nps
