// Trapezoidal motion planning over a list of moves, for the printing time of a program.
#include "nonplanar_slicer/gcode/print_time_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Core>

namespace nps {

namespace {

using Vec4 = Eigen::Vector4d;

constexpr double kTinyMm = 1e-9;

// One move as the planner sees it: a straight line of 'length' along 'unit' (X, Y, Z, E per
// mm of the path; E per mm of filament for E-only moves).
struct PlannedMove {
  double length = 0.0;
  Vec4 unit = Vec4::Zero();
  double cruise_speed = 0.0;
  double acceleration = 0.0;
  double jerk_safe_speed = 0.0;  // fastest start from (or stop to) a standstill
  double max_entry_speed = 0.0;
  double entry_speed = 0.0;
  double exit_speed = 0.0;
};

// The largest factor s <= 1 with s * |components| within 'limits' on every axis.
double scale_to_limits(const Vec4& per_unit, double value, const std::array<double, 4>& limits) {
  double allowed = value;
  for (int axis = 0; axis < 4; ++axis) {
    const double component = std::abs(per_unit[axis]);
    if (component > 0.0) allowed = std::min(allowed, limits[axis] / component);
  }
  return allowed;
}

// The largest speed at which jumping by 'velocity_change' (per unit of speed) respects the
// jerk of XY (as one vector), Z and E.
double jerk_limited_speed(const Vec4& velocity_change, double speed, const MotionLimits& limits) {
  const double xy = std::hypot(velocity_change[0], velocity_change[1]);
  const double z = std::abs(velocity_change[2]);
  const double e = std::abs(velocity_change[3]);
  if (xy > 0.0) speed = std::min(speed, limits.max_jerk_xy_mm_s / xy);
  if (z > 0.0) speed = std::min(speed, limits.max_jerk_z_mm_s / z);
  if (e > 0.0) speed = std::min(speed, limits.max_jerk_e_mm_s / e);
  return speed;
}

bool plan_move(const GcodeMove& move, const MotionLimits& limits, PlannedMove& planned) {
  const Vec3 xyz = move.to - move.from;
  const double filament = move.e_to - move.e_from;
  const double xyz_length = xyz.norm();
  planned.length = xyz_length > kTinyMm ? xyz_length : std::abs(filament);
  if (planned.length <= kTinyMm) return false;
  planned.unit = Vec4(xyz.x(), xyz.y(), xyz.z(), filament) / planned.length;
  const double requested = move.feedrate_mm_s > 0.0 ? move.feedrate_mm_s : 25.0;
  planned.cruise_speed = scale_to_limits(planned.unit, requested, limits.max_feedrate_mm_s);
  const double acceleration =
      xyz_length > kTinyMm ? limits.acceleration_mm_s2 : limits.retract_acceleration_mm_s2;
  planned.acceleration =
      scale_to_limits(planned.unit, acceleration, limits.max_acceleration_mm_s2);
  planned.jerk_safe_speed = jerk_limited_speed(planned.unit, planned.cruise_speed, limits);
  return true;
}

// Seconds to cover 'length' starting at 'entry', ending at 'exit', never above 'cruise'.
double trapezoid_time_s(double length, double entry, double exit, double cruise, double accel) {
  const double peak_reachable = std::sqrt((2.0 * accel * length + entry * entry + exit * exit) / 2.0);
  const double peak = std::min(cruise, peak_reachable);
  if (peak <= 0.0) return 0.0;
  const double accelerate = std::max(0.0, (peak * peak - entry * entry) / (2.0 * accel));
  const double decelerate = std::max(0.0, (peak * peak - exit * exit) / (2.0 * accel));
  const double cruise_length = std::max(0.0, length - accelerate - decelerate);
  return std::max(0.0, peak - entry) / accel + std::max(0.0, peak - exit) / accel +
         cruise_length / peak;
}

void plan_junction_speeds(std::vector<PlannedMove>& planned, const MotionLimits& limits) {
  for (std::size_t i = 0; i < planned.size(); ++i) {
    PlannedMove& move = planned[i];
    if (i == 0) {
      move.max_entry_speed = move.jerk_safe_speed;
      continue;
    }
    const PlannedMove& previous = planned[i - 1];
    const double common = std::min(previous.cruise_speed, move.cruise_speed);
    move.max_entry_speed = jerk_limited_speed(move.unit - previous.unit, common, limits);
  }
  // Backward: every move must be able to slow down to the entry speed of the next one.
  double next_entry = planned.empty() ? 0.0 : planned.back().jerk_safe_speed;
  for (std::size_t i = planned.size(); i-- > 0;) {
    PlannedMove& move = planned[i];
    move.exit_speed = next_entry;
    move.entry_speed = std::min(move.max_entry_speed,
                                std::sqrt(next_entry * next_entry +
                                          2.0 * move.acceleration * move.length));
    next_entry = move.entry_speed;
  }
  // Forward: and speed up no faster than its acceleration allows.
  for (std::size_t i = 0; i < planned.size(); ++i) {
    PlannedMove& move = planned[i];
    const double reachable =
        std::sqrt(move.entry_speed * move.entry_speed + 2.0 * move.acceleration * move.length);
    move.exit_speed = std::min(move.exit_speed, reachable);
    if (i + 1 < planned.size()) {
      planned[i + 1].entry_speed = std::min(planned[i + 1].entry_speed, move.exit_speed);
      move.exit_speed = planned[i + 1].entry_speed;
    }
  }
}

}  // namespace

MotionLimits motion_limits_from(const PrintConfig& config) {
  MotionLimits limits;
  limits.max_feedrate_mm_s = {config.machine_max_feedrate_x_mm_s, config.machine_max_feedrate_y_mm_s,
                              config.machine_max_feedrate_z_mm_s, config.machine_max_feedrate_e_mm_s};
  limits.max_acceleration_mm_s2 = {
      config.machine_max_acceleration_x_mm_s2, config.machine_max_acceleration_y_mm_s2,
      config.machine_max_acceleration_z_mm_s2, config.machine_max_acceleration_e_mm_s2};
  limits.acceleration_mm_s2 = config.machine_acceleration_mm_s2;
  limits.retract_acceleration_mm_s2 = config.machine_max_acceleration_e_mm_s2;
  limits.max_jerk_xy_mm_s = config.machine_max_jerk_xy_mm_s;
  limits.max_jerk_z_mm_s = config.machine_max_jerk_z_mm_s;
  limits.max_jerk_e_mm_s = config.machine_max_jerk_e_mm_s;
  return limits;
}

std::vector<double> estimate_move_times_s(const std::vector<GcodeMove>& moves,
                                          const MotionLimits& limits) {
  std::vector<PlannedMove> planned;
  std::vector<std::size_t> move_of_planned;
  planned.reserve(moves.size());
  for (std::size_t i = 0; i < moves.size(); ++i) {
    PlannedMove candidate;
    if (plan_move(moves[i], limits, candidate)) {
      planned.push_back(candidate);
      move_of_planned.push_back(i);
    }
  }
  plan_junction_speeds(planned, limits);
  std::vector<double> times(moves.size(), 0.0);
  for (std::size_t i = 0; i < planned.size(); ++i) {
    const PlannedMove& move = planned[i];
    times[move_of_planned[i]] = trapezoid_time_s(move.length, move.entry_speed, move.exit_speed,
                                                 move.cruise_speed, move.acceleration);
  }
  return times;
}

double estimate_print_time_s(const std::vector<GcodeMove>& moves, const MotionLimits& limits) {
  const std::vector<double> times = estimate_move_times_s(moves, limits);
  return std::accumulate(times.begin(), times.end(), 0.0);
}

std::string format_duration(double seconds) {
  long total = std::lround(std::max(0.0, seconds));
  const long days = total / 86400;
  const long hours = total / 3600 % 24;
  const long minutes = total / 60 % 60;
  const long secs = total % 60;
  std::string text;
  if (days > 0) text += std::to_string(days) + "d ";
  if (days > 0 || hours > 0) text += std::to_string(hours) + "h ";
  if (days > 0 || hours > 0 || minutes > 0) text += std::to_string(minutes) + "m ";
  return text + std::to_string(secs) + "s";
}

}  // namespace nps
