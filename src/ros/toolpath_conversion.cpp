// Turns a job's G-code into a nonplanar_slicer/Toolpath message (every move, SI units).
#include "nonplanar_slicer/ros/toolpath_conversion.hpp"

#include <cstdlib>
#include <map>
#include <sstream>
#include <vector>

#include "nonplanar_slicer/common/text.hpp"
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"

namespace nonplanar_slicer {
namespace {

constexpr double kMetresPerMm = 1e-3;

// What the comments say at a line of the G-code: the ;HEIGHT: and the ;NONPLANAR: shell in force.
struct LineContext {
  double height_mm = 0.0;
  int surface_id = -1;
  double surface_depth_mm = 0.0;
};

// The number after 'key' in 'text' ("surface 3 depth 0.6" -> 3 for "surface "); 'fallback' when
// it is not there.
double NumberAfter(const std::string& text, const std::string& key, double fallback) {
  const auto at = text.find(key);
  if (at == std::string::npos) return fallback;
  const char* start = text.c_str() + at + key.size();
  char* end = nullptr;
  const double value = std::strtod(start, &end);
  return end == start ? fallback : value;
}

// The context of every line of 'gcode_text' (index: 1-based line), from its comments. The
// reader knows ;TYPE:, ;WIDTH: and ;LAYER_CHANGE; these two it leaves to the writer's readers.
std::vector<LineContext> ReadLineContexts(const std::string& gcode_text) {
  std::vector<LineContext> contexts(1);
  LineContext current;
  std::istringstream in(gcode_text);
  for (std::string line; std::getline(in, line);) {
    const auto semicolon = line.find(';');
    if (semicolon != std::string::npos) {
      const std::string comment(nps::trim_space(std::string_view(line).substr(semicolon + 1)));
      if (comment.rfind("HEIGHT:", 0) == 0) {
        current.height_mm = NumberAfter(comment, "HEIGHT:", current.height_mm);
      } else if (comment.rfind("NONPLANAR:", 0) == 0) {
        const std::string shell = comment.substr(10);
        current.surface_id = static_cast<int>(NumberAfter(shell, "surface ", -1.0));
        current.surface_depth_mm = current.surface_id >= 0 ? NumberAfter(shell, "depth ", 0.0) : 0.0;
      }
    }
    contexts.push_back(current);
  }
  return contexts;
}

geometry_msgs::Pose VerticalToolAt(const nps::Vec3& tip_mm) {
  geometry_msgs::Pose pose;
  pose.position.x = tip_mm.x() * kMetresPerMm;
  pose.position.y = tip_mm.y() * kMetresPerMm;
  pose.position.z = tip_mm.z() * kMetresPerMm;
  pose.orientation.w = 1.0;  // the tool axis is the bed's z axis
  return pose;
}

}  // namespace

uint8_t ToToolpathRole(nps::ExtrusionRole role) {
  using nps::ExtrusionRole;
  switch (role) {  // no default: a new role fails the build (-Wswitch) until it has a constant
    case ExtrusionRole::ExternalPerimeter: return ToolpathSegment::ROLE_EXTERNAL_PERIMETER;
    case ExtrusionRole::Perimeter: return ToolpathSegment::ROLE_PERIMETER;
    case ExtrusionRole::GapFill: return ToolpathSegment::ROLE_GAP_FILL;
    case ExtrusionRole::InternalInfill: return ToolpathSegment::ROLE_INTERNAL_INFILL;
    case ExtrusionRole::SolidInfill:
    case ExtrusionRole::BottomSolidInfill: return ToolpathSegment::ROLE_SOLID_INFILL;  // one ;TYPE: for both
    case ExtrusionRole::TopSolidInfill: return ToolpathSegment::ROLE_TOP_SOLID_INFILL;
    case ExtrusionRole::Skirt:
    case ExtrusionRole::Brim: return ToolpathSegment::ROLE_SKIRT_BRIM;
    case ExtrusionRole::Ironing: return ToolpathSegment::ROLE_IRONING;
    case ExtrusionRole::BridgeInfill: return ToolpathSegment::ROLE_BRIDGE_INFILL;
    case ExtrusionRole::OverhangPerimeter: return ToolpathSegment::ROLE_OVERHANG_PERIMETER;
    case ExtrusionRole::SupportMaterial: return ToolpathSegment::ROLE_SUPPORT_MATERIAL;
    case ExtrusionRole::SupportInterface: return ToolpathSegment::ROLE_SUPPORT_INTERFACE;
  }
  return ToolpathSegment::ROLE_NONE;
}

uint8_t ToToolpathRole(const std::string& gcode_type) {
  // Derived from the slicer's own role list and names, so the two cannot drift apart.
  static const std::map<std::string, uint8_t> kRoles = [] {
    std::map<std::string, uint8_t> roles;
    for (const nps::ExtrusionRole role : nps::kExtrusionRoles) roles[nps::role_name(role)] = ToToolpathRole(role);
    return roles;
  }();
  const auto role = kRoles.find(gcode_type);
  return role == kRoles.end() ? static_cast<uint8_t>(ToolpathSegment::ROLE_NONE) : role->second;
}

Toolpath ToToolpath(const nps::ParsedGcode& parsed, const std::string& gcode_text, const std::string& frame_id,
                    double filament_diameter_mm) {
  Toolpath toolpath;
  toolpath.header.frame_id = frame_id;
  toolpath.filament_diameter = filament_diameter_mm * kMetresPerMm;
  if (parsed.moves.empty()) return toolpath;
  const std::vector<LineContext> contexts = ReadLineContexts(gcode_text);
  const nps::Vec3 start = parsed.moves.front().from;
  toolpath.start.x = start.x() * kMetresPerMm;
  toolpath.start.y = start.y() * kMetresPerMm;
  toolpath.start.z = start.z() * kMetresPerMm;
  toolpath.segments.reserve(parsed.moves.size());
  nps::Vec3 at = start;
  for (const nps::GcodeMove& move : parsed.moves) {
    const LineContext context =
        move.line > 0 && static_cast<std::size_t>(move.line) < contexts.size() ? contexts[move.line] : LineContext{};
    if (move.from != at) {  // the position was set (G28, G92), not moved to
      ToolpathSegment reset;
      reset.end = VerticalToolAt(move.from);
      reset.kind = ToolpathSegment::SET_POSITION;
      reset.layer = move.layer;
      reset.surface_id = -1;
      reset.gcode_line = static_cast<uint32_t>(move.line);
      toolpath.segments.push_back(reset);
    }
    ToolpathSegment segment;
    segment.end = VerticalToolAt(move.to);
    if (move.is_extrusion) {
      segment.kind = ToolpathSegment::EXTRUDE;
    } else if (move.is_travel) {
      segment.kind = ToolpathSegment::TRAVEL;
    } else if (move.is_retract) {
      segment.kind = ToolpathSegment::RETRACT;
    } else if (move.is_unretract) {
      segment.kind = ToolpathSegment::UNRETRACT;
    } else {
      segment.kind = ToolpathSegment::TRAVEL;  // named an axis, moved nothing: a travel of length 0
    }
    segment.role = move.is_extrusion ? ToToolpathRole(move.type) : static_cast<uint8_t>(ToolpathSegment::ROLE_NONE);
    segment.width = move.width_mm * kMetresPerMm;
    segment.layer_height = context.height_mm * kMetresPerMm;
    segment.extrusion = move.filament_mm() * kMetresPerMm;
    segment.feed_rate = move.feedrate_mm_s * kMetresPerMm;
    segment.layer = move.layer;
    segment.surface_id = move.is_extrusion ? context.surface_id : -1;
    segment.surface_depth = move.is_extrusion ? context.surface_depth_mm * kMetresPerMm : 0.0;
    segment.gcode_line = static_cast<uint32_t>(move.line);
    toolpath.segments.push_back(segment);
    at = move.to;
  }
  return toolpath;
}

}  // namespace nonplanar_slicer
