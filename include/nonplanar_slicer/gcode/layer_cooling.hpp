// Cooling of short layers: how much to slow each layer down and how hard to run the fan.
#pragma once

#include <vector>

#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/gcode/gcode_move.hpp"
#include "nonplanar_slicer/gcode/print_time_estimator.hpp"

namespace nps {

struct CoolingOptions {
  double min_layer_time_s = 0.0;       // 0: no slow-down
  double min_print_speed_mm_s = 10.0;  // slowed extrusions stay at least this fast
  int fan_speed_percent = 100;         // for layers at or above fan_below_layer_time_s
  int max_fan_speed_percent = 100;     // for layers at or below min_layer_time_s
  double fan_below_layer_time_s = 0.0; // 0: the fan stays at fan_speed_percent
  int disable_fan_first_layers = 1;    // fan off on these first layers
};

// The cooling options of 'config'.
CoolingOptions cooling_options(const PrintConfig& config);

// True when some layer's speed or fan can depend on its time, so the layers must be timed first.
bool cooling_needs_layer_times(const CoolingOptions& options);

// What one layer gets.
struct LayerCooling {
  double time_s = 0.0;         // estimated time of the layer as planned (before the slow-down)
  double speed_factor = 1.0;   // multiplies every extrusion speed of the layer (<= 1)
  int fan_percent = 0;         // 0: fan off
};

// The speed of an extrusion planned at 'speed_mm_s' on a layer slowed by 'factor': never under
// 'min_speed_mm_s' through the slow-down, and never faster than planned.
double slowed_speed_mm_s(double speed_mm_s, double factor, double min_speed_mm_s);

// Decides the cooling of 'layer_count' layers from 'moves' (every move of the print as planned
// without slow-down, each tagged with its layer; moves of layer -1, the start G-code, are
// ignored). A layer takes the time of the moves tagged with it: its layer change, travels and
// every extrusion, nonplanar shells homed in it included. A layer shorter than
// min_layer_time_s gets the largest factor whose slowed extrusions (slowed_speed_mm_s) make
// the estimate, under 'limits', reach min_layer_time_s; when min_print_speed_mm_s stops it
// short, the factor that reaches that speed everywhere.
std::vector<LayerCooling> plan_cooling(const std::vector<GcodeMove>& moves, int layer_count,
                                       const CoolingOptions& options, const MotionLimits& limits);

}  // namespace nps
