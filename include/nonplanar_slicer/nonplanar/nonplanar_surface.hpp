// Candidate nonplanar surfaces: upward facets within the angle limit, grouped, filtered, judged.
#pragma once

#include <string>
#include <vector>

#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps {

enum class SurfaceVerdict {
  Accepted,  // printed nonplanar as found
  Clipped,   // printed nonplanar on the collision-free part ('kept_area_mm2')
  Rejected,  // printed planar; 'reason' says why
};

const char* verdict_name(SurfaceVerdict verdict);

struct NonplanarSurface {
  int id = 0;
  std::vector<int> facets;  // indices into the placed mesh
  double area_mm2 = 0.0;    // of the horizontal projection
  double z_min_mm = 0.0;
  double z_max_mm = 0.0;
  double max_slope_deg = 0.0;
  ExPolygons projection;        // horizontal projection, clipped by the collision check
  ExPolygons found_projection;  // the projection as found, before clipping

  SurfaceVerdict verdict = SurfaceVerdict::Accepted;
  std::string reason;             // "too high: 12.3 mm > nonplanar_max_height_mm 10", ...
  double kept_area_mm2 = 0.0;     // projection area after clipping
  int collision_layer = -1;       // first layer (0-based) where the check found a collision
};

struct SurfaceFindOptions {
  double max_angle_deg = 20.0;
  double max_height_mm = 10.0;
  double min_area_mm2 = 20.0;
  // Surfaces flatter than this are printed exactly by planar layers: nothing to gain.
  double min_height_mm = 0.01;
  double resolution_mm = 0.0125;  // the projection is simplified to this
};

// Groups the facets of 'mesh' (placed on the bed) with normal.z >= cos(max_angle) into
// surfaces connected over shared edges (iteratively), measures them and rejects those too high,
// too small or flat. Every candidate is returned, rejected ones with their reason.
std::vector<NonplanarSurface> find_candidate_surfaces(const TriangleMesh& mesh,
                                                      const SurfaceFindOptions& options);

}  // namespace nps
