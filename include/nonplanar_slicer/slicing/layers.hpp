// The layer plan: where each layer starts and ends, and where the mesh is cut for it.
#pragma once

#include <vector>

namespace nps {

struct Layer {
  int index = 0;
  double bottom_z_mm = 0.0;
  double top_z_mm = 0.0;    // the nozzle height when printing the layer
  double slice_z_mm = 0.0;  // the mesh is cut here: the middle of the layer
  double height_mm() const { return top_z_mm - bottom_z_mm; }
};

// Plans layers for a part of 'object_height_mm': the first 'first_layer_height_mm' thick, the
// rest 'layer_height_mm'. The top of the last layer is the part's height: a remainder of at
// least a quarter layer gets a thin layer of its own, a smaller one thickens the last layer.
std::vector<Layer> plan_layers(double object_height_mm, double first_layer_height_mm,
                               double layer_height_mm);

}  // namespace nps
