// Turns ordered 3D toolpaths into Marlin G-code: heating, layers, travels, retraction, footer.
#pragma once

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "nonplanar_slicer/common/progress.hpp"
#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/geometry/head_underside.hpp"
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"

namespace nps {

struct GcodeStats {
  double estimated_time_s = 0.0;  // moves of the start G-code and the layers; heating, homing
                                  // and the end G-code are not timed
  double filament_mm = 0.0;       // filament pushed by extrusion moves
  double filament_volume_mm3 = 0.0;
  double filament_g = 0.0;        // with filament_density_g_cm3
  std::size_t line_count = 0;     // lines written, footer included
  int layer_count = 0;
  double max_z_mm = 0.0;          // highest point of an extrusion (travel lifts not counted)
};

// Cross-section of an extruded line in mm^2, Slic3r's flow model: a rectangle of the layer
// height with half circles at both sides, (width - height) * height + pi * (height / 2)^2.
// A line narrower than it is high (not a valid extrusion) is taken as an ellipse.
double extrusion_cross_section_mm2(double width_mm, double height_mm);

// Replaces every {option_key} in 'text' by that option's value in 'config'; 'template_name'
// ("start_gcode") names the template in errors. Unknown or unclosed placeholders throw
// InputError naming the placeholder and the closest known key.
std::string fill_gcode_template(const std::string& text, const PrintConfig& config,
                                const std::string& template_name);

// Writes the G-code that prints 'layers' (in order; paths in print order) with 'config' to
// 'out', reporting stage "gcode" with the fraction of layers written. The first element of
// 'layers' is the first layer (first-layer speed and temperatures).
// Extrusion: E of a segment = extrusion_cross_section_mm2(width, height) * flow_factor *
// extrusion_multiplier * L_xy / filament cross-section, where L_xy is the segment's XY length.
// A nonplanar shell is the planar one shifted vertically by its distance to the top, so the
// material it lays over a horizontal distance L_xy is width * height * L_xy whatever the slope
// (the 3D length would over-extrude by 1/cos(slope)); for planar segments L_xy is the length.
// A segment with no XY length extrudes nothing.
// Speed: every move's F is cut so |dz| / length * F <= machine_max_feedrate_z_mm_s (rounded
// down to whole mm/min), and the time estimate uses that F.
// Travel: a height map keeps the highest Z extruded over each cell. A travel shorter than
// retract_before_travel_mm goes straight when its straight line, Z interpolated, is nowhere
// below the material within a nozzle radius of it. Otherwise it retracts, rises vertically to
// max(current Z, target Z, layer Z) (or to the highest material along the way plus 0.2 mm when
// that is higher), adds retract_lift_mm, crosses horizontally, comes down vertically onto the
// target and unretracts. Moving to a new layer never lowers Z. With 'head' (its underside, as
// the reachability check saw it) the cruise height also clears the whole head: in rings of
// doubling radius around the way, the highest material within the ring's outer radius minus
// the head's lowest point over the ring.
// The same input gives byte-identical output.
// Throws InputError for bad templates, Cancelled when 'progress' asks to stop.
GcodeStats generate_gcode(const std::vector<LayerToolpaths>& layers, const PrintConfig& config,
                          std::ostream& out, const ProgressCallback& progress = {},
                          const HeadUnderside* head = nullptr);

}  // namespace nps
