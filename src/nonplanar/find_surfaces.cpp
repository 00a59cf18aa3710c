// Finding candidate nonplanar surfaces: facet filter, connected components, measures, filters.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/nonplanar/nonplanar_surface.hpp"

namespace nps {

const char* verdict_name(SurfaceVerdict verdict) {
  switch (verdict) {
    case SurfaceVerdict::Accepted: return "accepted";
    case SurfaceVerdict::Clipped: return "clipped";
    case SurfaceVerdict::Rejected: return "rejected";
  }
  return "?";
}

namespace {

// Connected components over shared edges with an explicit stack: meshes with millions of
// facets would overflow the call stack of a recursive flood fill.
std::vector<std::vector<int>> group_facets(const TriangleMesh& mesh, const std::vector<bool>& candidate) {
  std::vector<std::vector<int>> groups;
  std::vector<bool> seen(mesh.facets.size(), false);
  std::vector<int> stack;
  for (std::size_t start = 0; start < mesh.facets.size(); ++start) {
    if (!candidate[start] || seen[start]) continue;
    groups.emplace_back();
    stack.push_back(static_cast<int>(start));
    seen[start] = true;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      groups.back().push_back(f);
      for (int neighbour : mesh.neighbours[static_cast<std::size_t>(f)]) {
        if (neighbour < 0) continue;
        const auto n = static_cast<std::size_t>(neighbour);
        if (candidate[n] && !seen[n]) {
          seen[n] = true;
          stack.push_back(neighbour);
        }
      }
    }
    std::sort(groups.back().begin(), groups.back().end());
  }
  return groups;
}

// The outline of a facet group's projection: its boundary edges (shared with no facet of the
// group) chained into loops. Upward facets run counter-clockwise seen from above, so outer
// loops come out counter-clockwise and holes clockwise; a union tidies loops that touch. This
// is linear in the facet count, where a union of every triangle is quadratic in Clipper.
ExPolygons project_group(const TriangleMesh& mesh, const std::vector<int>& facets,
                         const std::vector<int>& group_of, int group, double resolution_mm) {
  std::unordered_map<int, std::vector<int>> edges_from;  // vertex -> boundary edges' ends
  for (int f : facets) {
    const auto& corners = mesh.facets[static_cast<std::size_t>(f)];
    for (int e = 0; e < 3; ++e) {
      const int n = mesh.neighbours[static_cast<std::size_t>(f)][static_cast<std::size_t>(e)];
      if (n >= 0 && group_of[static_cast<std::size_t>(n)] == group) continue;
      edges_from[corners[static_cast<std::size_t>(e)]].push_back(corners[static_cast<std::size_t>((e + 1) % 3)]);
    }
  }
  Polygons loops;
  // Walk in vertex order so the result does not depend on hash order.
  std::vector<int> starts;
  starts.reserve(edges_from.size());
  for (const auto& entry : edges_from) starts.push_back(entry.first);
  std::sort(starts.begin(), starts.end());
  for (int start : starts) {
    while (!edges_from[start].empty()) {
      Polygon loop;
      int at = start;
      while (true) {
        std::vector<int>& out = edges_from[at];
        if (out.empty()) break;
        const int next = out.back();
        out.pop_back();
        const Vec3& v = mesh.vertices[static_cast<std::size_t>(at)];
        loop.push_back(scaled_point(v.x(), v.y()));
        at = next;
        if (at == start) break;
      }
      if (loop.size() >= 3) loops.push_back(std::move(loop));
    }
  }
  // Simplified to the slices' resolution: a fine mesh gives a point every few micrometres.
  return simplify_ex(union_ex(loops), scaled(resolution_mm));
}

NonplanarSurface measure(const TriangleMesh& mesh, std::vector<int> facets, int id,
                         const std::vector<int>& group_of, double resolution_mm) {
  NonplanarSurface s;
  s.id = id;
  s.z_min_mm = INFINITY;
  s.z_max_mm = -INFINITY;
  double min_normal_z = 1.0;
  for (int f : facets) {
    for (int c = 0; c < 3; ++c) {
      const double z = mesh.corner(static_cast<std::size_t>(f), c).z();
      s.z_min_mm = std::min(s.z_min_mm, z);
      s.z_max_mm = std::max(s.z_max_mm, z);
    }
    min_normal_z = std::min(min_normal_z, mesh.facet_normals[static_cast<std::size_t>(f)].z());
  }
  s.max_slope_deg = std::acos(std::clamp(min_normal_z, -1.0, 1.0)) * 180.0 / M_PI;
  s.projection = project_group(mesh, facets, group_of, id, resolution_mm);
  s.found_projection = s.projection;
  s.area_mm2 = area_mm2(s.projection);
  s.kept_area_mm2 = s.area_mm2;
  s.facets = std::move(facets);
  return s;
}

void reject(NonplanarSurface& s, const std::string& reason) {
  s.verdict = SurfaceVerdict::Rejected;
  s.reason = reason;
  s.kept_area_mm2 = 0.0;
}

}  // namespace

std::vector<NonplanarSurface> find_candidate_surfaces(const TriangleMesh& mesh,
                                                      const SurfaceFindOptions& options) {
  // A tiny tolerance keeps a facet at exactly the limit (a 20 degree ramp at 20 degrees).
  const double min_normal_z = std::cos(options.max_angle_deg * M_PI / 180.0) - 1e-9;
  std::vector<bool> candidate(mesh.facets.size());
  for (std::size_t f = 0; f < mesh.facets.size(); ++f) candidate[f] = mesh.facet_normals[f].z() >= min_normal_z;

  std::vector<std::vector<int>> groups = group_facets(mesh, candidate);
  std::vector<int> group_of(mesh.facets.size(), -1);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (int f : groups[g]) group_of[static_cast<std::size_t>(f)] = static_cast<int>(g);
  }
  std::vector<NonplanarSurface> surfaces;
  int id = 0;
  for (std::vector<int>& group : groups) {
    NonplanarSurface s = measure(mesh, std::move(group), id, group_of, options.resolution_mm);
    ++id;
    char text[160];
    const double height = s.z_max_mm - s.z_min_mm;
    if (height < options.min_height_mm) {
      reject(s, "flat: planar layers print it exactly");
    } else if (height > options.max_height_mm) {
      std::snprintf(text, sizeof text, "too high: %.2f mm > nonplanar_max_height_mm %.2f", height, options.max_height_mm);
      reject(s, text);
    } else if (s.area_mm2 < options.min_area_mm2) {
      std::snprintf(text, sizeof text, "too small: %.2f mm2 < nonplanar_min_area_mm2 %.2f", s.area_mm2, options.min_area_mm2);
      reject(s, text);
    }
    surfaces.push_back(std::move(s));
  }
  return surfaces;
}

}  // namespace nps
