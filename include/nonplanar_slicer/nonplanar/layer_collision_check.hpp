// The layer-based collision check of a nonplanar surface against the printhead cone (thesis
// Algorithm 2), clipping the surface to its collision-free part instead of dropping it.
#pragma once

#include <vector>

#include "nonplanar_slicer/nonplanar/nonplanar_surface.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"

namespace nps {

struct ConeCheckOptions {
  double cone_angle_deg = 8.0;    // material above this angle from the nozzle tip is hit...
  double cone_height_mm = 50.0;   // ...up to this height above the tip
  double min_area_mm2 = 20.0;     // a clipped surface smaller than this is rejected
  double resolution_mm = 0.0125;  // polygon simplification
};

// Walks the layers from the lowest to the highest point of 's'. On each layer the collider is
// where the head's cone is when it prints the parts of 's' below (each grown by
// dz / tan(cone angle), up to the cone height); the part's slice outside the surface's own
// projection must not reach into it. Where it does, the parts of the surface whose cone
// reaches that material are cut away. Sets verdict, reason, kept area, collision layer and the
// clipped projection. 's' must not be rejected already.
void check_layer_collisions(NonplanarSurface& s, const std::vector<Layer>& layers,
                            const std::vector<ExPolygons>& slices, const ConeCheckOptions& options);

}  // namespace nps
