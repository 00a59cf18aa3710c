// Judges one sliced part: collisions in the replay, top error, kept and brute-force reachable nonplanar area per candidate surface.
#pragma once

#include <cstdint>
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
  int home_layer = -1;          // highest layer whose top is <= the surface's z_max
  double points_mm2 = 0.0;      // area of the surface's grid points
  double reachable_mm2 = -1.0;  // -1 when reachability was not computed
  double kept_mm2 = 0.0;        // grid points under a depth-0 bead
  double kept_unreachable_mm2 = 0.0;
  double kept_reachable_mm2 = 0.0;  // the reachable points that are kept: what "kept >= 95 % of reachable" counts
  std::vector<std::pair<int, double>> gcode_surfaces;  // G-code surface ids over it, with the area each covers
};

enum CellMark : std::uint8_t {
  kModel = 1,          // the model has a top here
  kCandidate = 2,      // a candidate surface's grid point
  kReachable = 4,      // ... that the brute force finds reachable
  kKept = 8,           // under a depth-0 bead
  kCollisionTip = 16,  // the tip of a collision's deepest sample
};

struct Judgement {
  std::vector<Collision> collisions;
  std::size_t samples = 0;
  // The nozzle Z of every depth-0 extrusion, each sample_step_mm, against the model's exact top
  // under the nozzle: how well the top shell follows the surface.
  TopError path_top;
  std::size_t path_buried_samples = 0;  // depth-0 samples inside another shell (>= 1 mm of solid above), left out
  // The replay's height field against the model's top on the cells under depth-0 beads. A bead
  // is flat at its nozzle Z across its width, so on a slope this holds width/4 * tan(slope)
  // even for a perfect path (0.02 mm at 10 degrees, 0.04 mm at 20).
  TopError kept_top;
  TopError upward_top;    // on every printed cell whose model top is an upward facet within the nonplanar angle
  // The nozzle Z of every visible extrusion sample (no material ends up more than a quarter layer
  // above it) over those upward facets against the model's top under it: what the slicer's
  // choice of Z gives, planar steps or contoured, without the flat bead's width/4 * tan(slope).
  TopError upward_path_top;
  double kept_mm2 = 0.0;  // area under depth-0 beads (anywhere)
  std::vector<std::pair<int, double>> kept_by_gcode_surface;
  std::vector<SurfaceResult> surfaces;  // the candidates, largest first
  // Sums over the candidates.
  double reachable_mm2 = 0.0, kept_on_candidates_mm2 = 0.0, kept_reachable_mm2 = 0.0, kept_unreachable_mm2 = 0.0;
  double replay_s = 0.0, reachability_s = 0.0;
  // Per cell of 'frame', what lies there (CellMark bits), for pictures and debugging.
  GridFrame frame;
  std::vector<std::uint8_t> cell_marks;

  // One line with the headline numbers, then one per collision (up to 'max_collisions') and surface.
  std::string summary(std::size_t max_collisions = 5) const;
};

// The grid points (every 'stride' cells of 'columns.frame()') inside 'surface' with its z there.
std::vector<std::pair<std::size_t, double>> surface_points(const TriangleMesh& mesh, const CandidateSurface& surface,
                                                           const GridFrame& frame, int stride);

// True per point when the cone with its apex at the point clears the material the planar layers
// up to 'home' leave (MeshColumns::planar_top), minus the tip zone.
std::vector<bool> reachable_points(const MeshColumns& columns,
                                   const std::vector<std::pair<std::size_t, double>>& points, int home,
                                   const CheckOptions& options);

// Replays 'gcode' and judges it against 'placed_mesh' (the mesh where the slicer put it on the
// bed). 'with_reachability' adds the brute-force reachable area of every candidate.
Judgement judge(const TriangleMesh& placed_mesh, const std::string& gcode, const CheckOptions& options,
                bool with_reachability);

}  // namespace nps::check
