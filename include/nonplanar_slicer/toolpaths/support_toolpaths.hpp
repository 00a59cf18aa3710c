// Support lines of a layer: the body as sparse lines that stack layer on layer, the interface dense.
#pragma once

#include <vector>

#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/slicing/support_areas.hpp"
#include "nonplanar_slicer/toolpaths/path_ordering.hpp"

namespace nps {

struct SupportPathOptions {
  SupportPattern pattern = SupportPattern::Rectilinear;
  double spacing_mm = 2.0;            // body lines
  double interface_spacing_mm = 0.5;  // interface lines
  double extrusion_width_mm = 0.45;
  double angle_deg = 0.0;             // body lines; the interface crosses them
};

// The support options of 'config'.
SupportPathOptions support_path_options(const PrintConfig& config);

// The unordered support paths of 'support' on layer 'layer_index' of 'height_mm'. The body lines
// keep one direction on every layer so they stack into walls; the interface is outlined by a loop
// along its edge and filled with lines across the body's.
// The first layer's body is as dense as the interface, so it holds on the bed.
std::vector<PlanarPath> plan_support_paths(const LayerSupport& support, int layer_index, double height_mm,
                                           const SupportPathOptions& options);

}  // namespace nps
