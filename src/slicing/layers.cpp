// Uniform layer planning with a separate first layer.
#include "nonplanar_slicer/slicing/layers.hpp"

#include <cmath>

#include "nonplanar_slicer/common/error.hpp"

namespace nps {

std::vector<Layer> plan_layers(double object_height_mm, double first_layer_height_mm,
                               double layer_height_mm) {
  if (!(object_height_mm > 0.0)) throw InputError("the part has no height (all its facets lie in one horizontal plane); a printable part needs volume");
  if (!(first_layer_height_mm > 0.0) || !(layer_height_mm > 0.0)) {
    throw InputError("layer heights must be positive");
  }
  // Snap to 1 nm so float noise in the mesh's height does not add a spurious sliver layer.
  constexpr double kEpsilon = 1e-6;
  std::vector<Layer> layers;
  double bottom = 0.0;
  double top = std::min(first_layer_height_mm, object_height_mm);
  while (true) {
    Layer layer;
    layer.index = static_cast<int>(layers.size());
    layer.bottom_z_mm = bottom;
    layer.top_z_mm = top;
    layers.push_back(layer);
    const double remainder = object_height_mm - top;
    if (remainder <= kEpsilon) break;
    if (remainder < layer_height_mm + kEpsilon) {
      if (remainder >= 0.25 * layer_height_mm) {
        bottom = top;
        top = object_height_mm;
        continue;
      }
      layers.back().top_z_mm = object_height_mm;
      break;
    }
    bottom = top;
    top = top + layer_height_mm;
  }
  for (Layer& layer : layers) layer.slice_z_mm = 0.5 * (layer.bottom_z_mm + layer.top_z_mm);
  return layers;
}

}  // namespace nps
