// The support of a placed part: overhangs, bridges, support areas, and the support that must wait
// for a nonplanar surface's shells.
#pragma once

#include <string>
#include <vector>

#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "nonplanar_slicer/nonplanar/nonplanar_surface.hpp"
#include "nonplanar_slicer/nonplanar/surface_height_field.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"
#include "nonplanar_slicer/slicing/overhangs.hpp"
#include "nonplanar_slicer/slicing/support_areas.hpp"
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"
#include "nonplanar_slicer/toolpaths/path_ordering.hpp"

namespace nps {

// Support that stands on a nonplanar surface (inside its projection, at or below its home layer):
// printed after the surface's shells, at the end of its home layer, layer by layer upwards.
struct DeferredSupport {
  int surface_id = 0;
  int home_layer = 0;
  ExPolygons surface_area;  // the surface's projection: the first layer over it follows it
  std::vector<std::pair<int, LayerSupport>> layers;  // (layer index, support), lowest first
};

struct PartSupport {
  std::vector<LayerOverhangs> overhangs;  // per layer
  OverhangSummary summary;
  std::vector<LayerSupport> areas;        // per layer, printed with the layer (empty: no support)
  std::vector<DeferredSupport> deferred;
};

// Finds the overhangs of 'slices' (the full part on 'layers') and, unless config.support is
// off, the support areas under them.
PartSupport plan_part_support(const PrintConfig& config, const TriangleMesh& mesh, const std::vector<Layer>& layers,
                              const std::vector<ExPolygons>& slices);

// Moves the support that stands on a nonplanar surface of 'surfaces' (not rejected) into
// 'support.deferred': at or below the surface's home layer, inside its found projection, and
// wholly above the surface (every corner of the support piece lies over a point of the surface
// lower than the layer's top), or resting, as a whole piece, on support deferred in the layer
// below. Support under
// the surface's projection but below the surface (under the part's overhangs, standing on the
// bed or on lower material) is printed in its own layer like any other (docs/print_order.md).
// The support beside a surface stays in its layers too: the reachability walk sees it
// (slices_with_support) and keeps the head's reach of it out of the surface, so no shell is
// printed within the head's reach of support printed before it.
void defer_support_on_surfaces(PartSupport& support, const TriangleMesh& mesh,
                               const std::vector<NonplanarSurface>& surfaces, const std::vector<Layer>& layers);

// Gives the deferred support of every surface that ended up rejected back to its own layers: the
// planar top it stands on is printed in layer order, so the support is too. Of a clipped surface,
// the deferred support farther than 'reach_mm' (the head's reach) from what was kept goes back
// as well: it stands on planar tops, and printed after the surface's home layer the head would
// come down to it beside whatever was printed around it meanwhile. Nearer, it stays deferred:
// back in its layers it would stand within the head's reach of the shells printed after it.
void restore_support_off_kept(PartSupport& support, const std::vector<NonplanarSurface>& surfaces,
                                 double reach_mm);

// 'slices' with the support printed with each layer added: the material the reachability walk sees.
std::vector<ExPolygons> slices_with_support(const std::vector<ExPolygons>& slices, const PartSupport& support);

// The ordered support paths of layer 'layer' (planar, at the layer's height).
std::vector<PlanarPath> support_paths_of_layer(const PartSupport& support, const Layer& layer, const PrintConfig& config);

// The deferred support of 'deferred' as layers of 3D toolpaths: each at its layer's height, but
// where a column starts on the surface its first layer follows 'surface' (z gap above it).
std::vector<LayerToolpaths> deferred_support_toolpaths(const DeferredSupport& deferred, const std::vector<Layer>& layers,
                                                       const SurfaceHeightField& surface, const PrintConfig& config,
                                                       Point& position);

// What the user should know: with support off, the unsupported area and where it starts, with
// the advice to turn support on; with support on, what was supported. Empty when nothing overhangs.
std::string support_note(const PartSupport& support, const std::vector<Layer>& layers, const PrintConfig& config);

}  // namespace nps
