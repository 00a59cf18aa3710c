// Support areas per layer: columns under the overhangs, kept clear of the part by the z and xy gaps.
#pragma once

#include <vector>

#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"
#include "nonplanar_slicer/slicing/overhangs.hpp"

namespace nps {

struct SupportAreaOptions {
  bool buildplate_only = false;  // only columns that reach the bed with nothing of the part under them
  double z_distance_mm = 0.2;    // air between the support's top and the part above, and below
  double xy_distance_mm = 0.6;   // air between support beads and the part's walls
  int interface_layers = 2;      // dense layers at the top of each column
  double extrusion_width_mm = 0.45;
};

// The support of one layer; 'body' and 'interface' do not overlap. Line centres go inside them.
struct LayerSupport {
  ExPolygons body;
  ExPolygons interface;
  bool empty() const { return body.empty() && interface.empty(); }
};

// Plans support under the unsupported overhangs of 'overhangs' (bridges stay unsupported):
// each overhang of layer j is carried down from the highest layer whose top lies at least
// z_distance_mm below layer j's bottom, to the bed or to the part ('buildplate_only': the bed
// alone). A layer's support keeps xy_distance_mm plus half a line from the part's slice there
// and from the part within z_distance_mm below it: 'slices' (the full part) and 'gap_slices'
// (the part cut z_distance_mm below each layer's bottom, which sees sloped and nonplanar tops
// the layer cuts miss; may be empty).
std::vector<LayerSupport> plan_support_areas(const std::vector<Layer>& layers, const std::vector<ExPolygons>& slices,
                                             const std::vector<ExPolygons>& gap_slices,
                                             const std::vector<LayerOverhangs>& overhangs,
                                             const SupportAreaOptions& options);

// The height at which 'plan_support_areas' cuts the part for layer 'layer' (its gap slice).
double support_gap_slice_z(const Layer& layer, double z_distance_mm);

}  // namespace nps
