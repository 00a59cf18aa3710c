// Turns a job's G-code into a nonplanar_slicer/Toolpath message (every move, SI units), the form a
// robot cell that does not speak G-code consumes.
#pragma once

#include <string>

#include "nonplanar_slicer/Toolpath.h"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"

namespace nonplanar_slicer {

// Converts 'parsed' (the moves nps::read_gcode found in 'gcode_text') into a Toolpath in frame
// 'frame_id': one segment per move, in order, positions and lengths in metres, feed rates in m/s.
// The width, layer height, layer and nonplanar surface of each segment come from the ;WIDTH:,
// ;HEIGHT:, ;LAYER_CHANGE and ;NONPLANAR: comments before its line; where a move does not start
// where the previous one ended (G28, G92 of an axis), a SET_POSITION segment says so.
// 'filament_diameter_mm' turns filament length into volume for the reader.
Toolpath ToToolpath(const nps::ParsedGcode& parsed, const std::string& gcode_text, const std::string& frame_id,
                    double filament_diameter_mm);

// The ToolpathSegment role of a G-code ;TYPE: name ("External perimeter", ...), from the
// slicer's role list (nps::kExtrusionRoles, nps::role_name); ROLE_NONE for names it does not know.
uint8_t ToToolpathRole(const std::string& gcode_type);
// The ToolpathSegment role of one of the slicer's roles.
uint8_t ToToolpathRole(nps::ExtrusionRole role);

}  // namespace nonplanar_slicer
