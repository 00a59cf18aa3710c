// Toolpaths of a nonplanar shell: planned as a planar layer would be, then projected onto the
// surface.
#pragma once

#include <vector>

#include "nonplanar_slicer/nonplanar/make_room.hpp"
#include "nonplanar_slicer/nonplanar/surface_height_field.hpp"
#include "nonplanar_slicer/toolpaths/layer_toolpaths.hpp"

namespace nps {

// A shell's paths as a planar layer of its height would have them, not ordered yet: they do not
// depend on where the nozzle comes from, so the shells are planned side by side.
struct ShellPlan {
  Layer layer;              // the stand-in planar layer (its index sets the fill direction)
  ToolpathOptions options;  // for the shell
  std::vector<IslandPaths> islands;
};

// Fills 'shell.area' with perimeters and solid infill (top solid for the top shell, solid
// below; the fill direction turns with the layer index).
ShellPlan plan_shell(const NonplanarShell& shell, const ToolpathOptions& options);

// Orders the paths of 'plan' from 'position' (updated) and projects every path onto 'surface'
// lowered by the shell's depth.
std::vector<ExtrusionPath> shell_toolpaths(const NonplanarShell& shell, ShellPlan plan,
                                           const SurfaceHeightField& surface, Point& position);

}  // namespace nps
