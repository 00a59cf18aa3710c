// Overhang detection (the layer minus the layer below grown by the support angle) and bridges with their best direction.
#include "nonplanar_slicer/slicing/overhangs.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Directions tried for a bridge, every kAngleStepDeg over half a turn.
constexpr double kAngleStepDeg = 7.5;
// A piece is a bridge when at least this share of its lines in the best direction ends on
// material at both ends.
constexpr double kBridgeAnchoredShare = 0.5;

// Parallel lines at 'angle_deg' through the box of 'area', 'spacing' apart.
Polylines lines_across(const ExPolygon& area, double angle_deg, coord_t spacing) {
  const double a = angle_deg * kPi / 180.0, c = std::cos(a), s = std::sin(a);
  // In a frame turned by the angle the lines are horizontal: u along, v across.
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (const Point& p : area.contour) {
    const double u = c * p.X + s * p.Y, v = -s * p.X + c * p.Y;
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  Polylines lines;
  for (double v = v0 + 0.5 * spacing; v < v1; v += spacing) {
    const double ua = u0 - spacing, ub = u1 + spacing;
    lines.push_back({Point(static_cast<coord_t>(std::llround(c * ua - s * v)), static_cast<coord_t>(std::llround(s * ua + c * v))),
                     Point(static_cast<coord_t>(std::llround(c * ub - s * v)), static_cast<coord_t>(std::llround(s * ub + c * v)))});
  }
  return lines;
}

// Best bridge direction of 'piece' over 'anchors' (the material it rests on, grown a little):
// the one whose lines end on anchors at both ends over the largest length.
Bridge best_bridge(const ExPolygon& piece, const ExPolygons& anchors, coord_t spacing) {
  Bridge best;
  best.area = piece;
  const ExPolygons reach = union_ex(ExPolygons{piece}, anchors);
  for (double angle = 0.0; angle < 180.0 - 1e-9; angle += kAngleStepDeg) {
    double anchored = 0.0, total = 0.0, span = 0.0;
    for (const Polyline& line : intersection_pl(lines_across(piece, angle, spacing), reach)) {
      if (line.size() < 2) continue;
      // Only the part over air counts; a line that starts and ends on an anchor carries it.
      double length = 0.0;
      for (const Polyline& air : intersection_pl({line}, {piece})) length += length_mm(air, false);
      if (length <= 0.0) continue;
      total += length;
      if (contains(anchors, line.front()) && contains(anchors, line.back())) {
        anchored += length;
        span = std::max(span, length);
      }
    }
    const double share = total > 0.0 ? anchored / total : 0.0;
    if (share > best.anchored_fraction + 1e-9) {
      best.anchored_fraction = share;
      best.angle_deg = angle;
      best.span_mm = span;
    }
  }
  return best;
}

// The overhangs of 'slice' over 'below', cut 'rise_mm' lower.
LayerOverhangs overhangs_of_layer(const ExPolygons& slice, const ExPolygons& below, double rise_mm,
                                  const OverhangOptions& o) {
  LayerOverhangs out;
  const coord_t reach = scaled(rise_mm * std::tan(o.threshold_deg * kPi / 180.0));
  // Slivers along walls at the threshold (facets, rounding) are no overhang.
  const coord_t noise = scaled(0.01);
  const ExPolygons raw = diff_ex(slice, offset_ex(below, reach));
  for (ExPolygon& piece : opening_ex(raw, noise, noise)) {
    if (area_mm2(piece) < o.min_area_mm2) continue;
    out.area.push_back(std::move(piece));
  }
  if (out.area.empty()) return out;
  const coord_t width = scaled(o.extrusion_width_mm);
  for (const ExPolygon& piece : out.area) {
    // Where the piece meets the layer below: each separate place is one anchor.
    const ExPolygons anchors = intersection_ex(offset_ex({piece}, reach + width), below);
    Bridge bridge;
    if (anchors.size() >= 2) bridge = best_bridge(piece, offset_ex(anchors, reach + width / 2), width);
    const bool too_long = o.bridge_max_length_mm > 0.0 && bridge.span_mm > o.bridge_max_length_mm;
    if (bridge.anchored_fraction >= kBridgeAnchoredShare && !too_long) {
      out.bridges.push_back(std::move(bridge));
    } else {
      out.unsupported.push_back(piece);
    }
  }
  if (!out.unsupported.empty()) {
    out.underside = intersection_ex(diff_ex(slice, below), offset_ex(out.unsupported, reach + width));
  }
  return out;
}

}  // namespace

std::vector<LayerOverhangs> find_overhangs(const std::vector<ExPolygons>& slices, const std::vector<Layer>& layers,
                                           const OverhangOptions& options) {
  std::vector<LayerOverhangs> result(slices.size());
  tbb::parallel_for(std::size_t(1), slices.size(), [&](std::size_t i) {
    // The walls rise from one cut to the next: that distance, not the layer's height, sets the reach.
    result[i] = overhangs_of_layer(slices[i], slices[i - 1], layers[i].slice_z_mm - layers[i - 1].slice_z_mm, options);
  });
  return result;
}

OverhangSummary summarize_overhangs(const std::vector<LayerOverhangs>& overhangs) {
  OverhangSummary summary;
  for (std::size_t i = 0; i < overhangs.size(); ++i) {
    const ExPolygons& here = overhangs[i].unsupported;
    summary.bridges += static_cast<int>(overhangs[i].bridges.size());
    if (here.empty()) continue;
    summary.unsupported_area_mm2 += area_mm2(overhangs[i].underside);
    // A region starts where the layer below has no unsupported region under it.
    const bool continues = i > 0 && !intersection_ex(here, offset_ex(overhangs[i - 1].unsupported, scaled(1.0))).empty();
    if (!continues) summary.start_layers.push_back(static_cast<int>(i));
  }
  return summary;
}

}  // namespace nps
