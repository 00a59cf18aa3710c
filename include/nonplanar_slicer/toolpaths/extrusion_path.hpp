// Toolpaths of a layer: extrusion paths in 3D millimetres, tagged with their feature.
#pragma once

#include <string>
#include <vector>

#include "nonplanar_slicer/geometry/point.hpp"

namespace nps {

// What a path prints; decides speed, G-code ;TYPE: comment and marker colour.
enum class ExtrusionRole {
  ExternalPerimeter,  // outermost wall, visible on the part
  Perimeter,          // inner walls
  GapFill,            // single lines in gaps too narrow for two walls
  InternalInfill,     // sparse infill
  SolidInfill,        // internal solid shells
  TopSolidInfill,     // the visible top surface
  BottomSolidInfill,  // the surface on the bed or over air
  Skirt,              // priming loops around the part
  Brim,               // adhesion loops attached to the first layer
  Ironing,            // the nozzle smoothing a top surface again with little flow
  BridgeInfill,       // lines across air from one anchor to another, in the bridge direction
  OverhangPerimeter,  // wall pieces with nothing under them within the support threshold
  SupportMaterial,    // the removable columns under overhangs
  SupportInterface,   // the dense top layers of the support, under the part
};

// Every role, in the enum's order: what tables keyed by role (a message's role map) derive from.
constexpr ExtrusionRole kExtrusionRoles[] = {
    ExtrusionRole::ExternalPerimeter, ExtrusionRole::Perimeter,        ExtrusionRole::GapFill,
    ExtrusionRole::InternalInfill,    ExtrusionRole::SolidInfill,      ExtrusionRole::TopSolidInfill,
    ExtrusionRole::BottomSolidInfill, ExtrusionRole::Skirt,            ExtrusionRole::Brim,
    ExtrusionRole::Ironing,           ExtrusionRole::BridgeInfill,     ExtrusionRole::OverhangPerimeter,
    ExtrusionRole::SupportMaterial,   ExtrusionRole::SupportInterface,
};

// The ;TYPE: comment PrusaSlicer's G-code viewer reads for 'role' ("External perimeter", ...).
const char* role_name(ExtrusionRole role);

struct ExtrusionPath {
  ExtrusionRole role = ExtrusionRole::Perimeter;
  std::vector<Vec3> points;  // mm; a closed loop repeats its first point at the end
  double width_mm = 0.45;    // extrusion width
  double height_mm = 0.2;    // layer height the line fills
  bool closed = false;       // a loop: ordering may start it at any vertex (seam)
  // Multiplies the extruded volume (flow correction of later stages); 1 for planar paths.
  double flow_factor = 1.0;
  // Follows the part's surface: Z changes along the path (a nonplanar shell).
  bool nonplanar = false;
  // For a nonplanar shell: how far below the surface it runs (0 for the top shell).
  double surface_depth_mm = 0.0;
  // For a nonplanar shell: the id of its surface (-1 for planar paths).
  int surface_id = -1;
  // Per point, the height of the bead under the nozzle (Z contouring varies it along a path;
  // the nozzle may ride above it, see nozzle_slope_compensation). Empty: height_mm everywhere.
  std::vector<double> bead_heights_mm;
  // Z contouring moved points of this planar path onto the model's top.
  bool contoured = false;
};

// Everything printed at one layer, in print order once ordered.
struct LayerToolpaths {
  int index = 0;
  double z_mm = 0.0;       // top of the layer
  double height_mm = 0.0;  // thickness of the layer
  std::vector<ExtrusionPath> paths;
};

}  // namespace nps
