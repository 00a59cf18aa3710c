// Making room in the layer stack: planar layers stop under each nonplanar surface, and the
// top shells move up to the surface as nonplanar shells.
#pragma once

#include <vector>

#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "nonplanar_slicer/nonplanar/nonplanar_surface.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"

namespace nps {

// One shell of a nonplanar stack: its area follows the surface 'depth_mm' below it.
struct NonplanarShell {
  int surface_id = 0;
  int shell = 0;        // 0 is the visible top shell
  int layer_index = 0;  // printed at the end of this layer
  double depth_mm = 0.0;
  double height_mm = 0.2;
  ExPolygons area;
};

struct RoomPlan {
  // Per layer: areas covered by a nonplanar stack; a top found there is no top.
  std::vector<ExPolygons> covered;
  std::vector<NonplanarShell> shells;
};

// True when the stack of 'surface', 'thickness_mm' thick, may take layer 'layer': its slice
// plane lies within the stack's thickness under the surface's range. make_room changes the
// slices of these layers only.
bool stack_may_take(const Layer& layer, const NonplanarSurface& surface, double thickness_mm);

// For every accepted or clipped surface of 'surfaces' (with 'shells' shells of
// 'shell_height_mm'): its home layer is the highest layer at or below its top; shell s is
// printed at the home layer minus s, 's * shell_height_mm' below the surface. Inside the
// surface's projection, planar layer i keeps only where the surface lies at least the stack's
// thickness above its slice plane (the mesh's slice at slice_z + thickness): the stack takes
// the rest. 'slices' are changed in place; new contours are simplified to 'resolution_mm'.
RoomPlan make_room(const TriangleMesh& mesh, const std::vector<Layer>& layers,
                   std::vector<ExPolygons>& slices, const std::vector<NonplanarSurface>& surfaces,
                   int shells, double shell_height_mm, double resolution_mm);

}  // namespace nps
