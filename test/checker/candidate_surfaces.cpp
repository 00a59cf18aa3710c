// Finds the candidate surfaces with a union-find over shared edges, as README "Nonplanar top layers" states the rules.
#include "checker/candidate_surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>

namespace nps::check {
namespace {

std::size_t root_of(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

std::vector<CandidateSurface> find_candidate_surfaces(const TriangleMesh& mesh, const SurfaceRules& rules) {
  const double min_nz = std::cos(rules.max_angle_deg * M_PI / 180.0);
  std::vector<bool> upward(mesh.facet_count());
  for (std::size_t f = 0; f < mesh.facet_count(); ++f) upward[f] = mesh.facet_normals[f].z() >= min_nz;
  std::vector<std::size_t> parent(mesh.facet_count());
  std::iota(parent.begin(), parent.end(), 0);
  std::map<std::pair<int, int>, std::size_t> first_facet_of_edge;
  for (std::size_t f = 0; f < mesh.facet_count(); ++f) {
    if (!upward[f]) continue;
    for (int e = 0; e < 3; ++e) {
      const int u = mesh.facets[f][static_cast<std::size_t>(e)],
                v = mesh.facets[f][static_cast<std::size_t>((e + 1) % 3)];
      const auto key = std::minmax(u, v);
      const auto [it, inserted] = first_facet_of_edge.emplace(key, f);
      if (!inserted) parent[root_of(parent, f)] = root_of(parent, it->second);
    }
  }
  std::map<std::size_t, CandidateSurface> groups;
  for (std::size_t f = 0; f < mesh.facet_count(); ++f) {
    if (!upward[f]) continue;
    CandidateSurface& s = groups[root_of(parent, f)];
    const Vec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
    if (s.facets.empty()) s.z_min = s.z_max = a.z();
    s.facets.push_back(f);
    s.area_mm2 += 0.5 * std::abs((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
    s.z_min = std::min({s.z_min, a.z(), b.z(), c.z()});
    s.z_max = std::max({s.z_max, a.z(), b.z(), c.z()});
    s.max_slope_deg = std::max(s.max_slope_deg, std::acos(std::min(1.0, mesh.facet_normals[f].z())) * 180.0 / M_PI);
  }
  std::vector<CandidateSurface> out;
  for (auto& [root, s] : groups) {
    if (s.z_max - s.z_min < rules.flat_below_mm)
      s.rejected_because = "flat";
    else if (s.z_max - s.z_min > rules.max_height_mm)
      s.rejected_because = "too tall";
    else if (s.area_mm2 < rules.min_area_mm2)
      s.rejected_because = "too small";
    s.candidate = s.rejected_because.empty();
    out.push_back(std::move(s));
  }
  std::sort(out.begin(), out.end(),
            [](const CandidateSurface& x, const CandidateSurface& y) { return x.area_mm2 > y.area_mm2; });
  return out;
}

}  // namespace nps::check
