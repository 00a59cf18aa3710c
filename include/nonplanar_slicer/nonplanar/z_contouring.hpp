// Z contouring of the planar top layers (each point of a top path moved in z, within its layer,
// onto the model's top above it) and the nozzle's lift on slopes (Jin et al. 2017).
#pragma once

#include <cstddef>
#include <vector>

#include "nonplanar_slicer/geometry/head_underside.hpp"
#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"

namespace nps {

struct ZContouringOptions {
  double min_z_mm = 0.0;  // layers starting lower stay flat (the first layer always does)
  bool top_solid_infill = true;
  bool external_perimeter = true;
  bool gap_fill = true;
  bool perimeter = true;
  bool solid_infill = true;
  double sample_step_mm = 0.1;  // the surface is looked up this often along every path
  // Samples within this of the straight line between their neighbours are dropped again: only
  // where the surface bends does a segment split.
  double tolerance_mm = 0.005;
};

struct ZContouringReport {
  std::size_t paths_contoured = 0;
  std::size_t points_moved = 0;    // samples that left their layer's plane
  std::size_t points_blocked = 0;  // samples that stay planar because the head would hit
};

// Moves every point of the planar paths of the chosen roles in 'toolpaths' (one entry per
// 'layers' entry, ordered) towards the lowest upward facet of 'mesh' above its layer's cut,
// when that facet lies within the layer's slab: between the layer's cut and the next layer's
// cut (layer top -/+ half a layer), where the next layer leaves the area open. Points whose
// surface lies higher stay where they are (a layer above prints there), and so do points where
// 'head' (null: none checked) would meet the material printed before at the moved height:
// the earlier layers as printed (their slices 'slices', contoured points and nonplanar shells
// included) and the layer's own slice at its top. The paths get per-point bead heights (the
// moved z minus the layer's bottom) for their flow.
ZContouringReport contour_top_paths(const TriangleMesh& mesh, const std::vector<Layer>& layers,
                                    const std::vector<ExPolygons>& slices, const HeadUnderside* head,
                                    const ZContouringOptions& options, std::vector<LayerToolpaths>& toolpaths);

// Raises every point of the paths whose z changes (nonplanar shells, contoured tops) by
// tip_diameter_mm / 2 * sin(theta), theta the steepest slope along the path at the point (of
// the segments meeting there), so the flat tip of the nozzle rides on the bead instead of
// cutting into it; never higher than the path rises or falls within half the tip of the point
// (a short step is no slope). The beads stay as they were: paths without per-point bead heights get them
// (height_mm), so their flow is that of the bead, not of the higher nozzle.
void compensate_nozzle_slope(std::vector<LayerToolpaths>& toolpaths, double tip_diameter_mm);

}  // namespace nps
