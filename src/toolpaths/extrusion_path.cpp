// The ;TYPE: names of extrusion roles, spelled as PrusaSlicer's G-code viewer expects them.
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"

namespace nps {

const char* role_name(ExtrusionRole role) {
  switch (role) {
    case ExtrusionRole::ExternalPerimeter: return "External perimeter";
    case ExtrusionRole::Perimeter: return "Perimeter";
    case ExtrusionRole::GapFill: return "Gap fill";
    case ExtrusionRole::InternalInfill: return "Internal infill";
    // The viewer knows no bottom role: bottoms are solid infill to it, as in PrusaSlicer.
    case ExtrusionRole::SolidInfill:
    case ExtrusionRole::BottomSolidInfill: return "Solid infill";
    case ExtrusionRole::TopSolidInfill: return "Top solid infill";
    case ExtrusionRole::Skirt:
    case ExtrusionRole::Brim: return "Skirt/Brim";
    case ExtrusionRole::Ironing: return "Ironing";
    case ExtrusionRole::BridgeInfill: return "Bridge infill";
    case ExtrusionRole::OverhangPerimeter: return "Overhang perimeter";
    case ExtrusionRole::SupportMaterial: return "Support material";
    case ExtrusionRole::SupportInterface: return "Support material interface";
  }
  return "Perimeter";
}

}  // namespace nps
