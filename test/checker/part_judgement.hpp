// Judges one sliced part: collisions in the replay, top error, kept and brute-force reachable nonplanar area per candidate surface.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "checker/candidate_surfaces.hpp"
#include "checker/check_options.hpp"
#include "checker/gcode_replay.hpp"
#include "checker/mesh_columns.hpp"

namespace nps::check {

struct TopError {
  double mean_mm = 0.0;
  double max_mm = 0.0;
  std::size_t cells = 0;  // cells measured (mean is 0 when none)
};

struct SurfaceResult {
  CandidateSurface surface;
  int home_layer = -1;             // highest layer whose top is <= the surface's z_max
  double points_mm2 = 0.0;         // area of the surface's grid points
  double reachable_mm2 = -1.0;     // -1 when reachability was not computed
  double kept_mm2 = 0.0;           // grid points under a depth-0 bead
  double kept_unreachable_mm2 = 0.0;
  std::vector<std::pair<int, double>> gcode_surfaces;  // G-code surface ids over it, with the area each covers
};

struct Judgement {
  std::vector<Collision> collisions;
  std::size_t samples = 0;
  TopError kept_top;     // on the cells under depth-0 beads
  TopError upward_top;   // on every printed cell whose model top is an upward facet within the nonplanar angle
  double kept_mm2 = 0.0;  // area under depth-0 beads (anywhere)
  std::vector<std::pair<int, double>> kept_by_gcode_surface;
  std::vector<SurfaceResult> surfaces;  // the candidates, largest first
  double reachable_mm2 = 0.0, kept_on_candidates_mm2 = 0.0;  // sums over the candidates
  double replay_s = 0.0, reachability_s = 0.0;

  // One line with the headline numbers, then one per collision (up to 'max_collisions') and surface.
  std::string summary(std::size_t max_collisions = 5) const;
};

// The grid points (every 'stride' cells of 'columns.frame()') inside 'surface' with its z there.
std::vector<std::pair<std::size_t, double>> surface_points(const TriangleMesh& mesh, const CandidateSurface& surface,
                                                           const GridFrame& frame, int stride);

// True per point when the cone with its apex at the point clears the material the planar layers
// up to 'home' leave (MeshColumns::planar_top), minus the tip zone.
std::vector<bool> reachable_points(const MeshColumns& columns, const std::vector<std::pair<std::size_t, double>>& points,
                                   int home, const CheckOptions& options);

// Replays 'gcode' and judges it against 'placed_mesh' (the mesh where the slicer put it on the
// bed). 'with_reachability' adds the brute-force reachable area of every candidate.
Judgement judge(const TriangleMesh& placed_mesh, const std::string& gcode, const CheckOptions& options,
                bool with_reachability);

}  // namespace nps::check
