// Z contouring of planar top paths onto the model's top, checked against the head, and the
// nozzle's lift on slopes.
#include "nonplanar_slicer/nonplanar/z_contouring.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/nonplanar/cell_grid.hpp"
#include "nonplanar_slicer/nonplanar/head_clearance.hpp"
#include "model_tops.hpp"

namespace nps {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A sample that moves less than this is planar (G-code has micrometres).
constexpr double kMovedMm = 5e-4;
// Cells of the material grid when no head gives its own.
constexpr double kMaskCellMm = 0.25;

bool contours_role(const ZContouringOptions& o, ExtrusionRole role) {
  switch (role) {
    case ExtrusionRole::TopSolidInfill: return o.top_solid_infill;
    case ExtrusionRole::ExternalPerimeter: return o.external_perimeter;
    case ExtrusionRole::GapFill: return o.gap_fill;
    case ExtrusionRole::Perimeter: return o.perimeter;
    case ExtrusionRole::SolidInfill: return o.solid_infill;
    default: return false;
  }
}

// One path's samples: every sample_step_mm along it, each with the z it would move to.
struct PathSamples {
  std::size_t path = 0;
  std::vector<Vec3> points;  // z: the moved height (the planar one where it stays)
  std::vector<char> moved;
  std::size_t moved_count = 0;
};

// Fills 's' (emptied first: one per thread keeps its buffers from path to path, as most paths
// never leave their plane and are dropped).
void sample_path(const ExtrusionPath& path, const Layer& layer, double next_cut_mm, const ModelTops& tops,
                 double step_mm, PathSamples& s) {
  s.points.clear();
  s.moved.clear();
  s.moved_count = 0;
  const double low = layer.slice_z_mm;
  const double z_from = low - 1e-6, z_to = next_cut_mm + 1e-9;
  // The top a sample moves to (NaN: none), from all facets or from its segment's crossings.
  const auto add_with = [&](const Vec3& p, double top) {
    const bool moves = !std::isnan(top) && std::abs(top - p.z()) > kMovedMm;
    s.points.emplace_back(p.x(), p.y(), moves ? std::max(top, low) : p.z());
    s.moved.push_back(moves ? 1 : 0);
    s.moved_count += moves ? 1 : 0;
  };
  const Vec3& front = path.points.front();
  add_with(front, tops.lowest_within(front.head<2>(), z_from, z_to));
  thread_local std::vector<ModelTops::Crossing> crossings;
  for (std::size_t i = 1; i < path.points.size(); ++i) {
    const Vec3& a = path.points[i - 1];
    const Vec3& b = path.points[i];
    double t_lo, t_hi;
    if (!tops.slab_crossings(a.head<2>(), b.head<2>(), z_from, z_to, crossings, t_lo, t_hi)) {
      add_with(b, kNaN);  // stays planar all along: its inner samples would be dropped again
      continue;
    }
    // Only the samples over the span (and one beyond each end) can move; the others are planar
    // points on a straight line, which the simplification drops anyway.
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).head<2>().norm() / step_mm)));
    const int first = std::max(1, static_cast<int>(std::floor(t_lo * steps)));
    const int last = std::min(steps, static_cast<int>(std::ceil(t_hi * steps)));
    std::size_t open = 0;
    for (int k = first; k <= last; ++k) {
      const double t = static_cast<double>(k) / steps;
      const Vec3 p = a + (b - a) * t;
      add_with(p, tops.lowest_crossing(crossings, open, t, p.head<2>(), z_from, z_to));
    }
    if (last < steps) add_with(b, kNaN);
  }
}

// What was printed so far, as the highest top per cell of the head's grid.
class PrintedSoFar {
 public:
  PrintedSoFar(const CellGrid& grid) : material_(grid) {}
  MaterialHeights& material() { return material_; }
  const CellGrid& grid() const { return material_.grid(); }

  int cell_of(const Vec2& xy) const {
    const CellGrid& g = grid();
    const int x = std::clamp(static_cast<int>(std::floor((xy.x() - g.origin.x()) / g.cell_mm)), 0, g.columns - 1);
    const int y = std::clamp(static_cast<int>(std::floor((xy.y() - g.origin.y()) / g.cell_mm)), 0, g.rows - 1);
    return static_cast<int>(g.index(x, y));
  }
  void raise(std::size_t cell, float z) { material_.raise(cell, z); }
  void add_slice(const std::vector<CellRun>& runs, double z) {
    const auto top = static_cast<float>(z);
    std::vector<float>& heights = material_.heights();
    for (const CellRun& run : runs) {
      for (int x = run.x0; x <= run.x1; ++x) {
        float& h = heights[grid().index(x, run.y)];
        h = std::max(h, top);
      }
      material_.note_raised(run.y, run.x0, run.x1, top);
    }
  }
  // The bead of a path: every cell within half its width of its points (sampled a cell apart).
  void add_path(const std::vector<Vec3>& points, double width_mm) {
    const CellGrid& g = grid();
    const int r = static_cast<int>(std::ceil(0.5 * width_mm / g.cell_mm));
    const auto add = [&](const Vec3& p) {
      const int c = cell_of(p.head<2>());
      const int cx = c % g.columns, cy = c / g.columns;
      for (int y = std::max(0, cy - r); y <= std::min(g.rows - 1, cy + r); ++y)
        for (int x = std::max(0, cx - r); x <= std::min(g.columns - 1, cx + r); ++x)
          raise(g.index(x, y), static_cast<float>(p.z()));
    };
    if (points.empty()) return;
    add(points.front());
    for (std::size_t i = 1; i < points.size(); ++i) {
      const Vec3& a = points[i - 1];
      const Vec3& b = points[i];
      const int steps = std::max(1, static_cast<int>(std::ceil((b - a).head<2>().norm() / g.cell_mm)));
      for (int k = 1; k <= steps; ++k) add(a + (b - a) * (static_cast<double>(k) / steps));
    }
  }

 private:
  MaterialHeights material_;
};

// Samples the head would meet at their moved height go back to the plane.
std::size_t drop_blocked(std::vector<PathSamples>& layer_samples, PrintedSoFar& printed, const HeadBlocks& head) {
  std::vector<int> cells;
  std::vector<float> tips;
  float lowest_tip = HeadUnderside::kNone;
  for (const PathSamples& s : layer_samples)
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      if (!s.moved[k]) continue;
      cells.push_back(printed.cell_of(s.points[k].head<2>()));
      tips.push_back(static_cast<float>(s.points[k].z()));
      lowest_tip = std::min(lowest_tip, tips.back());
    }
  if (cells.empty()) return 0;
  const MaterialHeights& material = printed.material();
  // Nothing printed rises above the lowest tip by more than this: head blocks higher are passed.
  const float rise = std::max(0.0f, material.highest() - lowest_tip);
  if (material.highest() <= lowest_tip + head.lowest()) return 0;
  std::vector<int> hits(cells.size(), -1);
  find_head_hits(material, head, cells, tips, hits, rise);
  std::size_t blocked = 0, q = 0;
  for (PathSamples& s : layer_samples)
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      if (!s.moved[k]) continue;
      if (hits[q++] >= 0) {
        s.moved[k] = 0;
        --s.moved_count;
        ++blocked;
      }
    }
  return blocked;
}

}  // namespace

ZContouringReport contour_top_paths(const TriangleMesh& mesh, const std::vector<Layer>& layers,
                                    const std::vector<ExPolygons>& slices, const HeadUnderside* head,
                                    const ZContouringOptions& options, std::vector<LayerToolpaths>& toolpaths) {
  ZContouringReport report;
  const CellGrid grid = grid_over(mesh, head ? head->cell_mm() : kMaskCellMm);
  std::unique_ptr<const ModelTops> model_tops;
  std::unique_ptr<PrintedSoFar> printed;
  std::unique_ptr<HeadUnderside> wide;
  std::unique_ptr<HeadBlocks> blocks;
  tbb::parallel_invoke([&] { model_tops = std::make_unique<const ModelTops>(mesh); },
                       [&] {
                         if (!head) return;
                         printed = std::make_unique<PrintedSoFar>(grid);
                         // A tip anywhere in its cell against material anywhere in its own, as the
                         // shells are checked.
                         wide = std::make_unique<HeadUnderside>(head->widened_by_one_cell());
                         blocks = std::make_unique<HeadBlocks>(*wide);
                       });
  const ModelTops& tops = *model_tops;
  const std::size_t n = std::min(layers.size(), toolpaths.size());
  // Sampling reads only the planar paths and the model, and rasterising only the slices: both
  // for all layers at once, side by side (a pass per layer would wait for its threads each time).
  std::vector<std::vector<PathSamples>> samples_of(n);
  std::vector<std::vector<CellRun>> slice_runs(printed ? std::min(n, slices.size()) : 0);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    const Layer& layer = layers[i];
    if (i < slice_runs.size()) slice_runs[i] = rasterize(grid, slices[i]);
    if (i == 0 || layer.bottom_z_mm < options.min_z_mm - 1e-9) return;
    const double next_cut = i + 1 < layers.size() ? layers[i + 1].slice_z_mm : layer.top_z_mm + 0.5 * layer.height_mm();
    thread_local PathSamples scratch;
    const std::vector<ExtrusionPath>& paths = toolpaths[i].paths;
    for (std::size_t p = 0; p < paths.size(); ++p) {
      const ExtrusionPath& path = paths[p];
      if (path.nonplanar || path.points.size() < 2 || !contours_role(options, path.role)) continue;
      sample_path(path, layer, next_cut, tops, options.sample_step_mm, scratch);
      if (scratch.moved_count == 0) continue;
      samples_of[i].push_back(scratch);
      samples_of[i].back().path = p;
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    const Layer& layer = layers[i];
    LayerToolpaths& lt = toolpaths[i];
    std::vector<PathSamples>& samples = samples_of[i];
    if (i < slice_runs.size()) printed->add_slice(slice_runs[i], layer.top_z_mm);
    if (printed && !samples.empty()) report.points_blocked += drop_blocked(samples, *printed, *blocks);
    for (PathSamples& s : samples) {
      if (s.moved_count == 0) continue;
      ExtrusionPath& path = lt.paths[s.path];
      for (std::size_t k = 0; k < s.points.size(); ++k)
        if (!s.moved[k]) s.points[k].z() = layer.top_z_mm;
      report.points_moved += s.moved_count;
      ++report.paths_contoured;
      path.points = simplify_path_3d(s.points, options.tolerance_mm);
      path.bead_heights_mm.clear();
      for (const Vec3& p : path.points) path.bead_heights_mm.push_back(p.z() - layer.bottom_z_mm);
      path.contoured = true;
    }
    if (!printed) continue;
    for (const ExtrusionPath& path : lt.paths)
      if (path.nonplanar || path.contoured) printed->add_path(path.points, path.width_mm);
  }
  return report;
}

namespace {

// A split point whose lifted height and bead are this near the straight line between its
// segment's ends adds a G-code move and nothing else.
constexpr double kLiftToleranceMm = 0.005;

// Splits every segment longer than 'tip_mm' 'tip_mm' / 2 from both ends, so a turn into a
// steeper segment lifts the nozzle only within the tip's reach of the corner. Returns which
// points are such splits.
std::vector<char> split_near_corners(ExtrusionPath& path, double tip_mm) {
  std::vector<Vec3> points{path.points.front()};
  std::vector<double> beads{path.bead_heights_mm.front()};
  std::vector<char> split{0};
  for (std::size_t i = 1; i < path.points.size(); ++i) {
    const Vec3& a = path.points[i - 1];
    const Vec3& b = path.points[i];
    const double length = (b - a).head<2>().norm();
    if (length > tip_mm) {
      for (double t : {0.5 * tip_mm / length, 1.0 - 0.5 * tip_mm / length}) {
        points.push_back(a + t * (b - a));
        beads.push_back(path.bead_heights_mm[i - 1] + t * (path.bead_heights_mm[i] - path.bead_heights_mm[i - 1]));
        split.push_back(1);
      }
    }
    points.push_back(b);
    beads.push_back(path.bead_heights_mm[i]);
    split.push_back(0);
  }
  path.points = std::move(points);
  path.bead_heights_mm = std::move(beads);
  return split;
}

// Drops the two split points of a segment again where the lift came out the same along it
// (its corners as steep as itself, as on most of a smooth shell).
void drop_needless_splits(ExtrusionPath& path, const std::vector<char>& split) {
  std::vector<char> keep(path.points.size(), 1);
  for (std::size_t i = 1; i + 2 < path.points.size(); ++i) {
    if (!split[i] || !split[i + 1]) continue;
    const Vec3 &a = path.points[i - 1], &b = path.points[i + 2];
    const double length = (b - a).head<2>().norm();
    bool needed = false;
    for (std::size_t k : {i, i + 1}) {
      const double t = length > 0.0 ? (path.points[k] - a).head<2>().norm() / length : 0.0;
      const double bead = path.bead_heights_mm[i - 1] + t * (path.bead_heights_mm[i + 2] - path.bead_heights_mm[i - 1]);
      needed = needed || std::abs(a.z() + t * (b.z() - a.z()) - path.points[k].z()) > kLiftToleranceMm ||
               std::abs(bead - path.bead_heights_mm[k]) > kLiftToleranceMm;
    }
    if (!needed) keep[i] = keep[i + 1] = 0;
    ++i;
  }
  std::size_t out = 0;
  for (std::size_t k = 0; k < path.points.size(); ++k) {
    if (!keep[k]) continue;
    path.points[out] = path.points[k];
    path.bead_heights_mm[out] = path.bead_heights_mm[k];
    ++out;
  }
  path.points.resize(out);
  path.bead_heights_mm.resize(out);
}

// The flat tip stands on the bead within half a tip of its centre: it never needs to ride higher
// than the path rises or falls there. On an even slope that is more than half a tip x sin; a short
// steep step (where a contoured path leaves the model's top and goes back to its plane) rises far
// less than its slope would ask for.
void cap_by_rise_within(const std::vector<Vec3>& points, double half_tip_mm, std::vector<double>& lift) {
  std::vector<double> along(points.size(), 0.0);  // XY length along the path
  for (std::size_t i = 1; i < points.size(); ++i)
    along[i] = along[i - 1] + (points[i] - points[i - 1]).head<2>().norm();
  const auto z_at = [&](double s) {  // the path's z at length 's' (clamped to its ends)
    const std::size_t j = std::upper_bound(along.begin(), along.end(), s) - along.begin();
    if (j == 0) return points.front().z();
    if (j >= points.size()) return points.back().z();
    const double span = along[j] - along[j - 1];
    const double t = span > 0.0 ? (s - along[j - 1]) / span : 1.0;
    return points[j - 1].z() + t * (points[j].z() - points[j - 1].z());
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    double rise = std::max(std::abs(z_at(along[i] - half_tip_mm) - points[i].z()),
                           std::abs(z_at(along[i] + half_tip_mm) - points[i].z()));
    // The points in between can stand higher or lower than the two ends of the reach.
    for (std::size_t j = i; j-- > 0 && along[i] - along[j] < half_tip_mm;)
      rise = std::max(rise, std::abs(points[j].z() - points[i].z()));
    for (std::size_t j = i + 1; j < points.size() && along[j] - along[i] < half_tip_mm; ++j)
      rise = std::max(rise, std::abs(points[j].z() - points[i].z()));
    lift[i] = std::min(lift[i], rise);
  }
}

}  // namespace

void compensate_nozzle_slope(std::vector<LayerToolpaths>& toolpaths, double tip_diameter_mm) {
  const double half_tip = 0.5 * tip_diameter_mm;
  for (LayerToolpaths& layer : toolpaths) {
    for (ExtrusionPath& path : layer.paths) {
      if ((!path.nonplanar && !path.contoured) || path.points.size() < 2) continue;
      if (path.bead_heights_mm.size() != path.points.size()) path.bead_heights_mm.assign(path.points.size(), path.height_mm);
      const std::vector<char> split = split_near_corners(path, tip_diameter_mm);
      // sin of the slope of each segment along the path (0 for a vertical or empty one).
      std::vector<double> sin_slope(path.points.size() - 1, 0.0);
      for (std::size_t i = 0; i + 1 < path.points.size(); ++i) {
        const Vec3 d = path.points[i + 1] - path.points[i];
        const double length = d.norm();
        if (length > 1e-9 && d.head<2>().norm() > 1e-9) sin_slope[i] = std::abs(d.z()) / length;
      }
      // A corner takes the steeper of its two segments: the tip stands on both there.
      std::vector<double> lift(path.points.size());
      for (std::size_t i = 0; i < path.points.size(); ++i) {
        const double before = i > 0 ? sin_slope[i - 1] : 0.0;
        const double after = i + 1 < path.points.size() ? sin_slope[i] : 0.0;
        lift[i] = half_tip * std::max(before, after);
      }
      cap_by_rise_within(path.points, half_tip, lift);
      for (std::size_t i = 0; i < path.points.size(); ++i) path.points[i].z() += lift[i];
      drop_needless_splits(path, split);
    }
  }
}

}  // namespace nps
