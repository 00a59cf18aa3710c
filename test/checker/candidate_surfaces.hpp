// The candidate nonplanar surfaces of a mesh, found again from the facets alone (upward facets grouped over shared edges, filtered).
#pragma once

#include <string>
#include <vector>

#include "checker/check_options.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps::check {

struct CandidateSurface {
  std::vector<std::size_t> facets;
  double area_mm2 = 0.0;  // projected on the bed
  double z_min = 0.0, z_max = 0.0;
  double max_slope_deg = 0.0;
  bool candidate = false;        // passed the rules
  std::string rejected_because;  // "flat", "too tall", "too small" when not a candidate
};

// Groups the facets of 'mesh' with normal.z >= cos(rules.max_angle_deg) into surfaces over
// shared edges (corners at the same vertex index) and applies the rules. Every group is returned,
// candidates or not, largest projected area first.
std::vector<CandidateSurface> find_candidate_surfaces(const TriangleMesh& mesh, const SurfaceRules& rules);

}  // namespace nps::check
