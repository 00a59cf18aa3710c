// Finding candidate nonplanar surfaces: facet filter, connected components, measures, filters.
#include <algorithm>
#include <cmath>
#include <cstdio>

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

NonplanarSurface measure(const TriangleMesh& mesh, std::vector<int> facets, int id) {
  NonplanarSurface s;
  s.id = id;
  s.z_min_mm = INFINITY;
  s.z_max_mm = -INFINITY;
  Polygons triangles;
  triangles.reserve(facets.size());
  double min_normal_z = 1.0;
  for (int f : facets) {
    Polygon triangle;
    for (int c = 0; c < 3; ++c) {
      const Vec3 v = mesh.corner(static_cast<std::size_t>(f), c);
      s.z_min_mm = std::min(s.z_min_mm, v.z());
      s.z_max_mm = std::max(s.z_max_mm, v.z());
      triangle.push_back(scaled_point(v.x(), v.y()));
    }
    if (ClipperLib::Area(triangle) < 0) std::reverse(triangle.begin(), triangle.end());
    triangles.push_back(std::move(triangle));
    min_normal_z = std::min(min_normal_z, mesh.facet_normals[static_cast<std::size_t>(f)].z());
  }
  s.max_slope_deg = std::acos(std::clamp(min_normal_z, -1.0, 1.0)) * 180.0 / M_PI;
  s.projection = union_ex(triangles);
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

  std::vector<NonplanarSurface> surfaces;
  int id = 0;
  for (std::vector<int>& group : group_facets(mesh, candidate)) {
    NonplanarSurface s = measure(mesh, std::move(group), id++);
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
