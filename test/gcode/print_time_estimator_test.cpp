// Tests of the print time estimate against the analytic trapezoid and the machine limits.
#include <gtest/gtest.h>

#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/gcode/print_time_estimator.hpp"

namespace nps {
namespace {

MotionLimits test_limits() {
  MotionLimits limits;
  limits.max_feedrate_mm_s = {300.0, 300.0, 12.0, 120.0};
  limits.max_acceleration_mm_s2 = {3000.0, 3000.0, 100.0, 5000.0};
  limits.acceleration_mm_s2 = 1500.0;
  limits.retract_acceleration_mm_s2 = 5000.0;
  limits.max_jerk_xy_mm_s = 10.0;
  limits.max_jerk_z_mm_s = 0.4;
  limits.max_jerk_e_mm_s = 5.0;
  return limits;
}

// Time of a trapezoid from 'start' up to 'cruise' and back down to 'start' over 'length'.
double analytic_trapezoid_s(double length, double start, double cruise, double accel) {
  const double ramp_length = (cruise * cruise - start * start) / (2.0 * accel);
  return 2.0 * (cruise - start) / accel + (length - 2.0 * ramp_length) / cruise;
}

double time_of(const std::string& gcode, const MotionLimits& limits = test_limits()) {
  return estimate_print_time_s(read_gcode_text(gcode).moves, limits);
}

TEST(PrintTimeEstimator, LongMoveIsCruiseTimePlusAccelerationOverhead) {
  // From rest the head may start at the jerk speed (10 mm/s), then accelerates at 1500 mm/s^2.
  const double expected = analytic_trapezoid_s(100.0, 10.0, 50.0, 1500.0);
  EXPECT_NEAR(time_of("G1 X100 F3000\n"), expected, 1e-9);
  EXPECT_GT(expected, 100.0 / 50.0);
}

TEST(PrintTimeEstimator, ZMoveIsLimitedByTheZAxis) {
  // Asked for 100 mm/s; Z allows 12 mm/s, 100 mm/s^2 and a jerk of 0.4 mm/s.
  const double expected = analytic_trapezoid_s(20.0, 0.4, 12.0, 100.0);
  EXPECT_NEAR(time_of("G1 Z20 F6000\n"), expected, 1e-9);
  EXPECT_GT(time_of("G1 Z20 F6000\n"), 20.0 / 12.0);
}

TEST(PrintTimeEstimator, DiagonalMoveIsLimitedByItsSlowestAxis) {
  // A move rising 1 mm per 10 mm of X: at 300 mm/s Z would need 30 mm/s; it gets 12 mm/s.
  const double time = time_of("G1 X100 Z10 F18000\n");
  const double length = std::hypot(100.0, 10.0);
  EXPECT_GT(time, length / (12.0 * length / 10.0));
}

TEST(PrintTimeEstimator, ShortMoveNeverReachesCruise) {
  // 2 mm at 1500 mm/s^2 from 10 mm/s peaks at sqrt(10^2 + 1500 * 2) = 55.7 mm/s, below 200.
  const double peak = std::sqrt(100.0 + 1500.0 * 2.0);
  EXPECT_NEAR(time_of("G1 X2 F12000\n"), 2.0 * (peak - 10.0) / 1500.0, 1e-9);
}

TEST(PrintTimeEstimator, StraightLineInSegmentsTakesAsLongAsInOne) {
  std::string segments = "G1 F3000\n";
  for (int i = 1; i <= 10; ++i) segments += "G1 X" + std::to_string(10 * i) + "\n";
  EXPECT_NEAR(time_of(segments), time_of("G1 X100 F3000\n"), 1e-9);
}

TEST(PrintTimeEstimator, SharpCornersCostTime) {
  const double straight = time_of("G1 X50 F6000\nG1 X100\n");
  const double corner = time_of("G1 X50 F6000\nG1 Y50\n");
  const double reversal = time_of("G1 X50 F6000\nG1 X0\n");
  EXPECT_LT(straight, corner);
  EXPECT_LT(corner, reversal);
}

TEST(PrintTimeEstimator, RetractionUsesTheExtruderLimits) {
  // E asked at 200 mm/s; E allows 120 mm/s, the retract acceleration 1000 mm/s^2 and a jerk
  // of 5 mm/s.
  MotionLimits limits = test_limits();
  limits.retract_acceleration_mm_s2 = 1000.0;
  const double expected_peak = std::sqrt((2.0 * 1000.0 * 5.0 + 25.0 + 25.0) / 2.0);
  ASSERT_LT(expected_peak, 120.0);
  EXPECT_NEAR(time_of("M83\nG1 E-5 F12000\n", limits), 2.0 * (expected_peak - 5.0) / 1000.0,
              1e-9);
  EXPECT_NEAR(time_of("M83\nG1 E-40 F12000\n", limits),
              analytic_trapezoid_s(40.0, 5.0, 120.0, 1000.0), 1e-9);
}

TEST(PrintTimeEstimator, MoveTimesSumToTheTotal) {
  const ParsedGcode parsed = read_gcode_text("G1 X10 F3000\nM104 S200\nG1 Y10\nG1 Y10\n");
  const std::vector<double> times = estimate_move_times_s(parsed.moves, test_limits());
  ASSERT_EQ(times.size(), parsed.moves.size());
  double sum = 0.0;
  for (double time : times) sum += time;
  EXPECT_NEAR(sum, estimate_print_time_s(parsed.moves, test_limits()), 1e-12);
}

TEST(PrintTimeEstimator, FormatsDurationsLikePrusaSlicer) {
  EXPECT_EQ(format_duration(3723.0), "1h 2m 3s");
  EXPECT_EQ(format_duration(42.4), "42s");
  EXPECT_EQ(format_duration(300.0), "5m 0s");
  EXPECT_EQ(format_duration(90061.0), "1d 1h 1m 1s");
}

}  // namespace
}  // namespace nps
