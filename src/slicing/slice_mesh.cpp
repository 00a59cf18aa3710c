// Mesh slicing: facet-plane intersections chained into loops over shared mesh edges.
#include "nonplanar_slicer/slicing/slice_mesh.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {
namespace {

using EdgeKey = std::uint64_t;

EdgeKey edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

// A cut through one facet, running so that the material lies on its left.
struct Segment {
  EdgeKey from_edge, to_edge;
  Point from, to;
};

// The point where the plane crosses edge (a, b); computed from the lower vertex id first so
// the two facets sharing the edge get the same bits.
Point cut_edge(const TriangleMesh& mesh, int a, int b, double z) {
  if (a > b) std::swap(a, b);
  const Vec3& p = mesh.vertices[static_cast<std::size_t>(a)];
  const Vec3& q = mesh.vertices[static_cast<std::size_t>(b)];
  const double t = (z - p.z()) / (q.z() - p.z());
  return scaled_point(p.x() + t * (q.x() - p.x()), p.y() + t * (q.y() - p.y()));
}

bool cut_facet(const TriangleMesh& mesh, std::size_t facet, double z, Segment& segment) {
  const auto& f = mesh.facets[facet];
  bool above[3];
  int above_count = 0;
  for (int i = 0; i < 3; ++i) {
    above[i] = mesh.vertices[static_cast<std::size_t>(f[i])].z() > z;
    above_count += above[i] ? 1 : 0;
  }
  if (above_count == 0 || above_count == 3) return false;
  // Walking the facet counter-clockwise (seen from outside), the edge that goes from above to
  // below starts the segment and the edge from below to above ends it: the outward normal is
  // then on the segment's right, the material on its left.
  int down = -1, up = -1;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (above[i] && !above[j]) down = i;
    if (!above[i] && above[j]) up = i;
  }
  segment.from_edge = edge_key(f[down], f[(down + 1) % 3]);
  segment.to_edge = edge_key(f[up], f[(up + 1) % 3]);
  segment.from = cut_edge(mesh, f[down], f[(down + 1) % 3], z);
  segment.to = cut_edge(mesh, f[up], f[(up + 1) % 3], z);
  return true;
}

double distance(const Point& a, const Point& b) {
  return std::hypot(static_cast<double>(a.X - b.X), static_cast<double>(a.Y - b.Y));
}

// Open chains (from holes in the mesh) closer than this are joined; 1 mm is far larger than
// float noise yet smaller than any feature a 0.4 mm nozzle prints on purpose.
constexpr double kMaxGapUnits = 1.0 * kUnitsPerMm;

// Joins open chains end to start, nearest first, then closes what is nearly closed.
Polygons close_open_chains(std::vector<Polyline> open, SliceReport& report) {
  Polygons loops;
  std::vector<bool> used(open.size(), false);
  for (std::size_t i = 0; i < open.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    Polyline chain = std::move(open[i]);
    while (true) {
      if (distance(chain.back(), chain.front()) <= kMaxGapUnits && chain.size() >= 3) break;
      double best = kMaxGapUnits;
      std::size_t best_j = open.size();
      for (std::size_t j = 0; j < open.size(); ++j) {
        if (used[j]) continue;
        const double d = distance(chain.back(), open[j].front());
        if (d <= best) {
          best = d;
          best_j = j;
        }
      }
      if (best_j == open.size()) break;
      used[best_j] = true;
      chain.insert(chain.end(), open[best_j].begin(), open[best_j].end());
    }
    if (chain.size() >= 3 && distance(chain.back(), chain.front()) <= kMaxGapUnits) {
      ++report.open_chains_closed;
      loops.push_back(std::move(chain));
    } else {
      ++report.open_chains_dropped;
    }
  }
  return loops;
}

ExPolygons slice_at(const TriangleMesh& mesh, const std::vector<std::uint32_t>& facets, double z,
                    SliceReport& report) {
  std::vector<Segment> segments;
  segments.reserve(facets.size());
  Segment segment;
  for (std::uint32_t facet : facets) {
    if (cut_facet(mesh, facet, z, segment)) segments.push_back(segment);
  }
  std::unordered_map<EdgeKey, std::size_t> starting_at;
  starting_at.reserve(segments.size() * 2);
  for (std::size_t i = 0; i < segments.size(); ++i) starting_at.emplace(segments[i].from_edge, i);

  // Chains that start at an edge no segment ends at come first, so an open chain (a hole in
  // the mesh) is walked whole from its true beginning; what is left are closed loops.
  std::unordered_set<EdgeKey> ends_somewhere;
  ends_somewhere.reserve(segments.size() * 2);
  for (const Segment& s : segments) ends_somewhere.insert(s.to_edge);
  std::vector<std::size_t> starts;
  starts.reserve(segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (!ends_somewhere.count(segments[i].from_edge)) starts.push_back(i);
  }
  const std::size_t open_starts = starts.size();
  for (std::size_t i = 0; i < segments.size(); ++i) starts.push_back(i);

  std::vector<bool> used(segments.size(), false);
  Polygons loops;
  std::vector<Polyline> open;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const std::size_t start = starts[k];
    if (used[start]) continue;
    Polyline chain;
    std::size_t current = start;
    bool closed = false;
    while (true) {
      used[current] = true;
      chain.push_back(segments[current].from);
      const auto next = starting_at.find(segments[current].to_edge);
      if (next == starting_at.end()) break;
      if (next->second == start && k >= open_starts) {
        closed = true;
        break;
      }
      if (used[next->second]) break;
      current = next->second;
    }
    if (closed) {
      if (chain.size() >= 3) loops.push_back(std::move(chain));
    } else {
      chain.push_back(segments[current].to);
      open.push_back(std::move(chain));
    }
  }
  if (!open.empty()) {
    Polygons mended = close_open_chains(std::move(open), report);
    loops.insert(loops.end(), mended.begin(), mended.end());
  }
  return union_ex(loops);
}

}  // namespace

std::vector<ExPolygons> slice_mesh(const TriangleMesh& mesh, const std::vector<double>& slice_z_mm,
                                   SliceReport* report, const ProgressCallback& progress) {
  const std::size_t layer_count = slice_z_mm.size();
  std::vector<ExPolygons> slices(layer_count);
  if (layer_count == 0) return slices;

  // Bucket every facet into the layers whose plane crosses it, so each layer sees only its own.
  std::vector<std::vector<std::uint32_t>> facets_of_layer(layer_count);
  for (std::size_t f = 0; f < mesh.facets.size(); ++f) {
    double lo = INFINITY, hi = -INFINITY;
    for (int c = 0; c < 3; ++c) {
      const double z = mesh.corner(f, c).z();
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
    // Crossed planes satisfy lo <= z < hi (a vertex on the plane counts as below).
    auto first = std::lower_bound(slice_z_mm.begin(), slice_z_mm.end(), lo);
    auto last = std::lower_bound(slice_z_mm.begin(), slice_z_mm.end(), hi);
    for (auto it = first; it != last; ++it) {
      facets_of_layer[static_cast<std::size_t>(it - slice_z_mm.begin())].push_back(
          static_cast<std::uint32_t>(f));
    }
  }

  std::vector<SliceReport> reports(layer_count);
  report_progress(progress, {"slice", 0.1, -1});
  tbb::parallel_for(std::size_t(0), layer_count, [&](std::size_t i) {
    slices[i] = slice_at(mesh, facets_of_layer[i], slice_z_mm[i], reports[i]);
  });
  if (report) {
    for (const SliceReport& r : reports) {
      report->open_chains_closed += r.open_chains_closed;
      report->open_chains_dropped += r.open_chains_dropped;
    }
  }
  return slices;
}

}  // namespace nps
