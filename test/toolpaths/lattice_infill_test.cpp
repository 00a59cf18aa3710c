// Tests of gyroid and honeycomb infill: lines inside the sparse region, with the density's volume.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "nonplanar_slicer/toolpaths/infill.hpp"

namespace nps {
namespace {

// The region: a 30 x 30 mm square from (10, 10) with a round hole of radius 5 at (25, 25),
// as a 64-gon; judged below with plain geometry, not with the polygon library.
constexpr double kSide = 30.0, kX0 = 10.0, kY0 = 10.0, kHoleX = 25.0, kHoleY = 25.0, kHoleR = 5.0;
constexpr int kHoleSegments = 64;

ExPolygons region_with_hole() {
  ExPolygon e;
  e.contour = {scaled_point(kX0, kY0), scaled_point(kX0 + kSide, kY0), scaled_point(kX0 + kSide, kY0 + kSide),
               scaled_point(kX0, kY0 + kSide)};
  Polygon hole;
  for (int i = kHoleSegments - 1; i >= 0; --i) {  // clockwise
    const double a = 2.0 * M_PI * i / kHoleSegments;
    hole.push_back(scaled_point(kHoleX + kHoleR * std::cos(a), kHoleY + kHoleR * std::sin(a)));
  }
  e.holes.push_back(hole);
  return {e};
}

// The 64-gon's area, and the inscribed radius its edges keep from the centre.
double region_area_mm2() {
  return kSide * kSide - 0.5 * kHoleSegments * kHoleR * kHoleR * std::sin(2.0 * M_PI / kHoleSegments);
}
double hole_inner_radius() { return kHoleR * std::cos(M_PI / kHoleSegments); }

// How far 'x, y' is inside the region (negative: outside), by the square's sides and the hole.
double depth_inside(double x, double y) {
  const double square = std::min({x - kX0, kX0 + kSide - x, y - kY0, kY0 + kSide - y});
  const double hole = std::hypot(x - kHoleX, y - kHoleY) - kHoleR;
  return std::min(square, hole);
}

double polyline_length_mm(const Polyline& line) {
  double length = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    length += std::hypot(unscaled(line[i].X - line[i - 1].X), unscaled(line[i].Y - line[i - 1].Y));
  }
  return length;
}

class LatticeInfill : public ::testing::TestWithParam<std::tuple<InfillPattern, double>> {};

TEST_P(LatticeInfill, StaysInsideTheRegionWithTheDensitysVolume) {
  const auto [pattern, density] = GetParam();
  const double spacing_mm = 0.45, layer_mm = 0.2;
  // 30 mm of layers: several periods of the gyroid, whose share per layer varies with height.
  const int layers = 150;
  FillOptions options;
  options.pattern = pattern;
  options.density = density;
  options.angle_deg = 45.0;
  options.spacing = scaled(spacing_mm);
  double length_mm = 0.0;
  double deepest_outside_mm = 0.0;
  for (int layer = 0; layer < layers; ++layer) {
    options.z_mm = layer_mm * (layer + 0.5);
    const FillPaths paths = fill_area(region_with_hole(), options);
    EXPECT_TRUE(paths.loops.empty());
    for (const Polyline& line : paths.lines) {
      length_mm += polyline_length_mm(line);
      for (std::size_t i = 0; i < line.size(); ++i) {
        const double x = unscaled(line[i].X), y = unscaled(line[i].Y);
        deepest_outside_mm = std::min(deepest_outside_mm, depth_inside(x, y));
        if (i > 0) {  // the middle of each segment too: the hole is round
          const double mx = 0.5 * (x + unscaled(line[i - 1].X)), my = 0.5 * (y + unscaled(line[i - 1].Y));
          deepest_outside_mm = std::min(deepest_outside_mm, depth_inside(mx, my) + (kHoleR - hole_inner_radius()));
        }
      }
    }
  }
  // Line centres keep half a line inside (their edges then touch the region's edge).
  EXPECT_GE(deepest_outside_mm, -0.01) << "a line leaves the region";
  // Volume: a line every spacing_mm at 100 % fills the region; so length x spacing = density x area.
  const double volume = length_mm * spacing_mm * layer_mm;
  const double expected = density * region_area_mm2() * layer_mm * layers;
  EXPECT_NEAR(volume / expected, 1.0, 0.10) << "extruded " << volume << " mm3 for " << expected << " mm3";
}

INSTANTIATE_TEST_SUITE_P(PatternsAndDensities, LatticeInfill,
                         ::testing::Combine(::testing::Values(InfillPattern::Gyroid, InfillPattern::Honeycomb),
                                            ::testing::Values(0.1, 0.2, 0.4)));

TEST(LatticeInfill, LinesStayHalfALineInsideTheEdge) {
  for (InfillPattern pattern : {InfillPattern::Gyroid, InfillPattern::Honeycomb}) {
    FillOptions options;
    options.pattern = pattern;
    options.density = 0.3;
    options.spacing = scaled(0.45);
    options.z_mm = 1.1;
    const FillPaths paths = fill_area(region_with_hole(), options);
    ASSERT_FALSE(paths.lines.empty());
    for (const Polyline& line : paths.lines) {
      for (const Point& p : line) {
        EXPECT_GE(depth_inside(unscaled(p.X), unscaled(p.Y)), 0.225 - 0.01 - (kHoleR - hole_inner_radius()));
      }
    }
  }
}

// The gyroid is one 3D lattice: a layer's lines continue from those of the layer below (each
// point has a line of the next layer near it), so the walls stack.
TEST(LatticeInfill, GyroidLayersStackIntoOneLattice) {
  FillOptions options;
  options.pattern = InfillPattern::Gyroid;
  options.density = 0.2;
  options.spacing = scaled(0.45);
  options.z_mm = 3.1;
  const FillPaths below = fill_area(region_with_hole(), options);
  options.z_mm = 3.3;
  const FillPaths above = fill_area(region_with_hole(), options);
  int far = 0, total = 0;
  for (const Polyline& line : below.lines) {
    for (const Point& p : line) {
      double nearest = INFINITY;
      for (const Polyline& other : above.lines) {
        for (std::size_t i = 1; i < other.size(); ++i) {
          // Distance from p to the segment.
          const double ax = other[i - 1].X, ay = other[i - 1].Y, bx = other[i].X, by = other[i].Y;
          const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
          const double t = len2 > 0 ? std::clamp(((p.X - ax) * dx + (p.Y - ay) * dy) / len2, 0.0, 1.0) : 0.0;
          nearest = std::min(nearest, std::hypot(p.X - ax - t * dx, p.Y - ay - t * dy));
        }
      }
      ++total;
      if (unscaled(static_cast<coord_t>(nearest)) > 0.45) ++far;
    }
  }
  ASSERT_GT(total, 100);
  EXPECT_LT(far, total / 50) << far << " of " << total << " points have no line of the next layer within a line width";
}

}  // namespace
}  // namespace nps
