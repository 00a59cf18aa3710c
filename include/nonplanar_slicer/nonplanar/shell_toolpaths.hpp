// Toolpaths of a nonplanar shell: planned as a planar layer would be, then projected onto the
// surface.
#pragma once

#include <vector>

#include "nonplanar_slicer/nonplanar/make_room.hpp"
#include "nonplanar_slicer/nonplanar/surface_height_field.hpp"
#include "nonplanar_slicer/toolpaths/layer_toolpaths.hpp"

namespace nps {

// Fills 'shell.area' with perimeters and solid infill (top solid for the top shell, solid
// below; the fill direction turns with the layer index), orders the paths from 'position'
// (updated), and projects every path onto 'surface' lowered by the shell's depth.
std::vector<ExtrusionPath> plan_shell_toolpaths(const NonplanarShell& shell,
                                                const SurfaceHeightField& surface,
                                                const ToolpathOptions& options, Point& position);

}  // namespace nps
