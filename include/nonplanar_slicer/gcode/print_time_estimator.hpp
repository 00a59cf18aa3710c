// Printing time of a list of moves under the machine's feedrate, acceleration and jerk limits.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/gcode/gcode_move.hpp"

namespace nps {

// Per axis in the order X, Y, Z, E.
struct MotionLimits {
  std::array<double, 4> max_feedrate_mm_s = {300.0, 300.0, 12.0, 120.0};
  std::array<double, 4> max_acceleration_mm_s2 = {3000.0, 3000.0, 100.0, 5000.0};
  double acceleration_mm_s2 = 1500.0;          // moves with XYZ motion
  double retract_acceleration_mm_s2 = 5000.0;  // E-only moves
  double max_jerk_xy_mm_s = 10.0;              // instant speed change allowed in the XY plane
  double max_jerk_z_mm_s = 0.4;
  double max_jerk_e_mm_s = 5.0;
};

// The machine_max_* and machine_acceleration options of 'config'; E-only moves accelerate at
// machine_max_acceleration_e_mm_s2.
MotionLimits motion_limits_from(const PrintConfig& config);

// Returns the seconds each of 'moves' takes. Model (close to Marlin's planner, over the whole
// program instead of a 16-move window): each move's feedrate is cut so no axis exceeds its
// maximum feedrate, its acceleration so no axis exceeds its maximum acceleration; the speed at
// a junction is the largest common speed at which no axis (XY together, Z, E) changes speed by
// more than its jerk; the program starts and ends at the first/last move's jerk-safe speed;
// a backward then forward pass makes every speed reachable within each move's acceleration;
// each move is then a trapezoid (accelerate, cruise, decelerate) or a triangle.
// Commands between moves (heating, dwell, homing) take no time here.
std::vector<double> estimate_move_times_s(const std::vector<GcodeMove>& moves,
                                          const MotionLimits& limits);

// The sum of estimate_move_times_s.
double estimate_print_time_s(const std::vector<GcodeMove>& moves, const MotionLimits& limits);

// "1d 2h 3m 4s" with leading zero units left out ("5m 0s", "42s"), as PrusaSlicer writes it.
std::string format_duration(double seconds);

}  // namespace nps
