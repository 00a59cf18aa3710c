// Which part of each nonplanar surface the printhead can print, asked exactly: the head at each
// point of each shell against the material printed before that point in the real print order.
#pragma once

#include <functional>
#include <vector>

#include "nonplanar_slicer/geometry/head_underside.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "nonplanar_slicer/nonplanar/nonplanar_surface.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"

namespace nps {

struct ReachabilityOptions {
  int shells = 3;                 // top_solid_layers
  double shell_height_mm = 0.2;   // layer_height_mm
  double min_area_mm2 = 20.0;     // a surface left smaller than this prints planar
};

// Where a lower shell (shell >= 1) cannot be printed although the top shell above it can.
struct ShellHole {
  int surface_id = 0;
  int shell = 1;
  ExPolygons area;
};

struct ReachabilityResult {
  std::vector<ShellHole> shell_holes;
  int passes = 0;  // walks through the print until nothing more was cut
};

// Decides for every surface of 'surfaces' not rejected yet which part of its projection the
// head can print, on the grid of 'head' (its cell size): a point is kept when the head with its
// tip on every shell there clears all material printed before that shell (planar layers up to
// the shell's layer, with the room made under the kept surfaces; the shells printed earlier;
// the shell itself), outside the tip zone 'head' carries. What is cut prints planar, which
// adds material, so the walk repeats until nothing changes. Sets projection, verdict, reason,
// kept_area_mm2 and collision_layer. 'slices' are the planar slices before room is made.
// The walk's passes are one thread's work: 'alongside' (if any) runs beside them, and is done
// when this returns.
ReachabilityResult check_reachability(const TriangleMesh& mesh, const std::vector<Layer>& layers,
                                      const std::vector<ExPolygons>& slices,
                                      std::vector<NonplanarSurface>& surfaces, const HeadUnderside& head,
                                      const ReachabilityOptions& options,
                                      const std::function<void()>& alongside = {});

}  // namespace nps
