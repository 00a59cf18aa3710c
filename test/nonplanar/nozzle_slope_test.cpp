// The nozzle's lift on slopes (Jin et al. 2017) on paths the test lays out: an even slope, a short step and a smooth curve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "nonplanar_slicer/nonplanar/z_contouring.hpp"

namespace nps {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One contoured path through 'points' (0.2 mm beads), lifted for a flat tip of 'tip_mm'.
ExtrusionPath lifted(const std::vector<Vec3>& points, double tip_mm) {
  ExtrusionPath path;
  path.role = ExtrusionRole::ExternalPerimeter;
  path.width_mm = 0.45;
  path.height_mm = 0.2;
  path.points = points;
  path.contoured = true;
  std::vector<LayerToolpaths> layers(1);
  layers[0].paths.push_back(path);
  compensate_nozzle_slope(layers, tip_mm);
  return layers[0].paths[0];
}

// The z the path 'points' has at 'x' (the paths here run along x).
double z_along(const std::vector<Vec3>& points, double x) {
  for (std::size_t i = 1; i < points.size(); ++i)
    if (x <= points[i].x() + 1e-12) {
      const double t = (x - points[i - 1].x()) / (points[i].x() - points[i - 1].x());
      return points[i - 1].z() + t * (points[i].z() - points[i - 1].z());
    }
  return points.back().z();
}

TEST(NozzleSlopeLift, AnEvenSlopeLiftsTheTipByHalfItsWidthTimesTheSine) {
  const double tip = 0.8, slope_deg = 20.0;
  const std::vector<Vec3> ramp = {Vec3(0, 0, 1), Vec3(10, 0, 1 + 10 * std::tan(slope_deg * kPi / 180.0))};
  const ExtrusionPath path = lifted(ramp, tip);
  const double expected = 0.5 * tip * std::sin(slope_deg * kPi / 180.0);
  for (const Vec3& p : path.points)
    EXPECT_NEAR(p.z() - z_along(ramp, p.x()), expected, 1e-9) << "at x = " << p.x();
  for (double bead : path.bead_heights_mm) EXPECT_DOUBLE_EQ(bead, 0.2) << "the bead, and so the flow, stays";
}

// A contoured path leaving the model's top drops back to its plane in a step: 0.09 mm over
// 0.1 mm is 42 degrees, but a tip 0.8 mm wide standing on it never needs to rise more than the
// step; on the flat beyond half a tip it does not rise at all.
TEST(NozzleSlopeLift, AShortStepLiftsTheTipByNoMoreThanTheStep) {
  const double tip = 0.8, step = 0.09;
  const std::vector<Vec3> stepped = {Vec3(0, 0, 1.0), Vec3(5.0, 0, 1.0), Vec3(5.1, 0, 1.0 + step), Vec3(10.0, 0, 1.0 + step)};
  const ExtrusionPath path = lifted(stepped, tip);
  double highest = 0.0;
  for (const Vec3& p : path.points) {
    const double lift = p.z() - z_along(stepped, p.x());
    highest = std::max(highest, lift);
    EXPECT_LE(lift, step + 1e-9) << "at x = " << p.x() << ": higher than the step asks";
    if (p.x() < 5.0 - 0.5 * tip - 1e-9 || p.x() > 5.1 + 0.5 * tip + 1e-9)
      EXPECT_NEAR(lift, 0.0, 1e-9) << "at x = " << p.x() << ": beyond the tip's reach of the step";
  }
  EXPECT_GT(highest, 0.5 * step) << "at the step the tip must still rise onto it";
}

// A shell over a sphere of 110 mm radius, in segments of 1.25 mm: each turns by 0.65 degrees,
// so the lift changes by under 5 um from one to the next. The tip must stand at least as high
// as every segment's own slope asks, and no higher than 5 um above the steeper of the two
// slopes at a point; where the lift comes out straight along a segment, no split point stays.
TEST(NozzleSlopeLift, ASmoothCurveLiftsEverySegmentEnoughAndAddsNoMoves) {
  const double tip = 0.8, radius = 110.0;
  std::vector<Vec3> arc;
  for (int i = 0; i <= 16; ++i) {
    const double x = 1.25 * i;  // the sphere's top at x = 30: slopes from 15.8 down to 5.2 degrees
    arc.emplace_back(x, 0.0, std::sqrt(radius * radius - (30.0 - x) * (30.0 - x)));
  }
  const ExtrusionPath path = lifted(arc, tip);
  EXPECT_EQ(path.points.size(), arc.size()) << "split points that lift nothing are moves for nothing";
  const auto ask = [&](std::size_t segment) {  // D/2 sin of the slope of arc segment 'segment'
    const Vec3 d = arc[segment + 1] - arc[segment];
    return 0.5 * tip * std::abs(d.z()) / d.norm();
  };
  for (const Vec3& p : path.points) {
    const double lift = p.z() - z_along(arc, p.x());
    std::size_t k = 0;
    while (k + 2 < arc.size() && p.x() > arc[k + 1].x() + 1e-9) ++k;
    const bool at_corner = std::abs(p.x() - arc[k + 1].x()) < 1e-9 && k + 2 < arc.size();
    const double own = at_corner ? std::max(ask(k), ask(k + 1)) : ask(k);
    EXPECT_GE(lift, (at_corner ? std::min(ask(k), ask(k + 1)) : own) - 1e-9) << "at x = " << p.x() << ": the tip digs in";
    EXPECT_LE(lift, own + 0.005 + 1e-9) << "at x = " << p.x() << ": higher than the slope asks";
  }
  for (double bead : path.bead_heights_mm) EXPECT_DOUBLE_EQ(bead, 0.2);
}

}  // namespace
}  // namespace nps
