// plan_cooling: times every layer as planned, then finds its slow-down factor and fan speed.
#include "nonplanar_slicer/gcode/layer_cooling.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace nps {

namespace {

// The F the writer rounds to is at most half a mm/min off; aiming this little above the
// minimum keeps the written program at or above it.
constexpr double kTargetMargin = 1.002;
constexpr int kBisectionSteps = 40;

int fan_percent_for(int layer, double time_s, const CoolingOptions& o) {
  if (layer < o.disable_fan_first_layers) return 0;
  if (o.fan_below_layer_time_s <= 0.0 || time_s >= o.fan_below_layer_time_s) return o.fan_speed_percent;
  const double full_at = std::min(o.min_layer_time_s, o.fan_below_layer_time_s);
  if (time_s <= full_at) return o.max_fan_speed_percent;
  const double rise = (o.fan_below_layer_time_s - time_s) / (o.fan_below_layer_time_s - full_at);
  return static_cast<int>(std::lround(o.fan_speed_percent + rise * (o.max_fan_speed_percent - o.fan_speed_percent)));
}

// The time of 'layer_moves' alone when every extrusion is slowed by 'factor'.
double slowed_time_s(std::vector<GcodeMove> layer_moves, const std::vector<double>& planned_speeds,
                     double factor, const CoolingOptions& o, const MotionLimits& limits) {
  for (std::size_t i = 0; i < layer_moves.size(); ++i) {
    if (layer_moves[i].is_extrusion) {
      layer_moves[i].feedrate_mm_s = slowed_speed_mm_s(planned_speeds[i], factor, o.min_print_speed_mm_s);
    }
  }
  return estimate_print_time_s(layer_moves, limits);
}

// The largest factor that makes 'layer_moves' take 'target_s' (alone, as the estimator times
// them), or the factor that brings every extrusion to the minimum speed when that is not enough.
double slow_down_factor(const std::vector<GcodeMove>& layer_moves, double target_s, const CoolingOptions& o,
                        const MotionLimits& limits) {
  std::vector<double> planned(layer_moves.size(), 0.0);
  double all_at_minimum = 1.0;
  for (std::size_t i = 0; i < layer_moves.size(); ++i) {
    planned[i] = layer_moves[i].feedrate_mm_s;
    if (layer_moves[i].is_extrusion && planned[i] > o.min_print_speed_mm_s) {
      all_at_minimum = std::min(all_at_minimum, o.min_print_speed_mm_s / planned[i]);
    }
  }
  if (all_at_minimum >= 1.0) return 1.0;  // nothing to slow down
  if (slowed_time_s(layer_moves, planned, all_at_minimum, o, limits) <= target_s) return all_at_minimum;
  double low = all_at_minimum, high = 1.0;  // time(low) > target, time(high) < target
  for (int step = 0; step < kBisectionSteps; ++step) {
    const double middle = 0.5 * (low + high);
    if (slowed_time_s(layer_moves, planned, middle, o, limits) >= target_s) {
      low = middle;
    } else {
      high = middle;
    }
  }
  return low;
}

}  // namespace

CoolingOptions cooling_options(const PrintConfig& config) {
  CoolingOptions o;
  o.min_layer_time_s = config.min_layer_time_s;
  o.min_print_speed_mm_s = config.min_print_speed_mm_s;
  o.fan_speed_percent = config.fan_speed_percent;
  o.max_fan_speed_percent = config.max_fan_speed_percent;
  o.fan_below_layer_time_s = config.fan_below_layer_time_s;
  o.disable_fan_first_layers = config.disable_fan_first_layers;
  return o;
}

bool cooling_needs_layer_times(const CoolingOptions& options) {
  return options.min_layer_time_s > 0.0 || options.fan_below_layer_time_s > 0.0;
}

double slowed_speed_mm_s(double speed_mm_s, double factor, double min_speed_mm_s) {
  if (factor >= 1.0) return speed_mm_s;
  return std::min(speed_mm_s, std::max(speed_mm_s * factor, min_speed_mm_s));
}

std::vector<LayerCooling> plan_cooling(const std::vector<GcodeMove>& moves, int layer_count,
                                       const CoolingOptions& options, const MotionLimits& limits) {
  std::vector<LayerCooling> cooling(static_cast<std::size_t>(std::max(0, layer_count)));
  std::vector<std::vector<GcodeMove>> by_layer(cooling.size());
  const std::vector<double> times = estimate_move_times_s(moves, limits);
  for (std::size_t i = 0; i < moves.size(); ++i) {
    const int layer = moves[i].layer;
    if (layer < 0 || layer >= layer_count) continue;
    cooling[static_cast<std::size_t>(layer)].time_s += times[i];
    if (options.min_layer_time_s > 0.0) by_layer[static_cast<std::size_t>(layer)].push_back(moves[i]);
  }
  for (std::size_t layer = 0; layer < cooling.size(); ++layer) {
    LayerCooling& c = cooling[layer];
    c.fan_percent = fan_percent_for(static_cast<int>(layer), c.time_s, options);
    if (options.min_layer_time_s <= 0.0 || c.time_s >= options.min_layer_time_s || by_layer[layer].empty()) continue;
    // Timed alone, a layer starts and ends at rest; the target moves by what that changes.
    const double alone_s = estimate_print_time_s(by_layer[layer], limits);
    const double target_s = options.min_layer_time_s * kTargetMargin + (alone_s - c.time_s);
    c.speed_factor = slow_down_factor(by_layer[layer], target_s, options, limits);
  }
  return cooling;
}

}  // namespace nps
