// Perimeter generation by repeated inward offsets, with gap fill along thin leftovers.
#include "nonplanar_slicer/toolpaths/perimeters.hpp"

#include <algorithm>
#include <cmath>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {
namespace {

double perimeter_length_units(const ExPolygon& e) {
  double l = length_mm(e.contour, true);
  for (const Polygon& h : e.holes) l += length_mm(h, true);
  return l * kUnitsPerMm;
}

// The longest open path through a thin region: its shrunk outline split at its two farthest
// points, one side kept. Good enough for strips, which is what gaps between loops are.
Polyline centre_line(const ExPolygon& thin, coord_t half_width) {
  ExPolygons core = offset_ex({thin}, -std::max<coord_t>(half_width - 10, 1));
  const Polygon& loop = core.empty() ? thin.contour : core.front().contour;
  if (loop.size() < 2) return {};
  std::size_t a = 0, b = 0;
  double best = -1.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    for (std::size_t j = i + 1; j < loop.size(); ++j) {
      const double d = std::hypot(static_cast<double>(loop[i].X - loop[j].X),
                                  static_cast<double>(loop[i].Y - loop[j].Y));
      if (d > best) {
        best = d;
        a = i;
        b = j;
      }
    }
  }
  return Polyline(loop.begin() + static_cast<long>(a), loop.begin() + static_cast<long>(b) + 1);
}

void add_gap_fill(const ExPolygons& gaps, const PerimeterOptions& options,
                  std::vector<GapFillLine>& out) {
  const coord_t min_width = options.width / 5;
  for (const ExPolygon& gap : gaps) {
    const double area_units = area_mm2(gap) * kUnitsPerMm * kUnitsPerMm;
    const double outline = perimeter_length_units(gap);
    if (outline <= 0.0) continue;
    // A strip of width w and length l has area w*l and outline ~2l.
    const double width = 2.0 * area_units / outline;
    if (width < static_cast<double>(min_width)) continue;
    const double clamped = std::min(width, static_cast<double>(options.spacing));
    Polyline line = centre_line(gap, static_cast<coord_t>(clamped / 2));
    if (length_mm(line, false) * kUnitsPerMm < 2.0 * static_cast<double>(options.width)) continue;
    out.push_back({std::move(line), clamped / kUnitsPerMm});
  }
}

IslandPerimeters perimeters_of_island(const ExPolygon& island, const PerimeterOptions& options) {
  IslandPerimeters result;
  result.island = island;
  ExPolygons outer_edge = {island};  // where the next loop's outer edge runs
  const coord_t half_spacing = options.spacing / 2;
  for (int depth = 0; depth < options.perimeters; ++depth) {
    // The first loop's centre sits half a width in; each next one a spacing further.
    const coord_t inset = depth == 0 ? options.width / 2 : half_spacing;
    ExPolygons centre = offset_ex(outer_edge, -inset);
    // What the loop covers is 'centre' grown back by 'inset'; what it leaves out of
    // 'outer_edge' is too narrow for a loop and gets a single gap-fill line.
    if (options.gap_fill) {
      add_gap_fill(diff_ex(outer_edge, offset_ex(centre, inset)), options, result.gap_fill);
    }
    if (centre.empty()) {
      outer_edge.clear();
      break;
    }
    for (const ExPolygon& e : centre) {
      result.loops.push_back({e.contour, depth, false});
      for (const Polygon& hole : e.holes) result.loops.push_back({hole, depth, true});
    }
    outer_edge = offset_ex(centre, -half_spacing);
  }
  if (options.perimeters == 0) outer_edge = {island};
  result.fill_area = options.infill_overlap > 0 && !outer_edge.empty()
                         ? intersection_ex(offset_ex(outer_edge, options.infill_overlap), {island})
                         : outer_edge;
  return result;
}

}  // namespace

std::vector<IslandPerimeters> generate_perimeters(const ExPolygons& slices,
                                                  const PerimeterOptions& options) {
  std::vector<IslandPerimeters> islands;
  islands.reserve(slices.size());
  for (const ExPolygon& island : slices) islands.push_back(perimeters_of_island(island, options));
  return islands;
}

}  // namespace nps
