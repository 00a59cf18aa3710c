// Tests of perimeters, infill, skirt/brim and ordering: paths stay where they belong.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/toolpaths/infill.hpp"
#include "nonplanar_slicer/toolpaths/layer_toolpaths.hpp"
#include "nonplanar_slicer/toolpaths/path_ordering.hpp"
#include "nonplanar_slicer/toolpaths/perimeters.hpp"
#include "nonplanar_slicer/toolpaths/skirt_brim.hpp"

namespace nps {
namespace {

ExPolygon rectangle(double x0, double y0, double w, double h) {
  return {{scaled_point(x0, y0), scaled_point(x0 + w, y0), scaled_point(x0 + w, y0 + h), scaled_point(x0, y0 + h)}, {}};
}

ExPolygon square_with_hole() {
  ExPolygon e = rectangle(0, 0, 20, 20);
  e.holes.push_back({scaled_point(6, 6), scaled_point(6, 14), scaled_point(14, 14), scaled_point(14, 6)});
  return e;
}

PerimeterOptions options_for(int perimeters) {
  PerimeterOptions o;
  o.perimeters = perimeters;
  o.width = scaled(0.45);
  o.spacing = scaled(line_spacing_mm(0.45, 0.2));
  return o;
}

TEST(Perimeters, EveryLoopLiesInsideItsContourHalfAWidthFromTheEdge) {
  const ExPolygons slice = {square_with_hole()};
  const auto islands = generate_perimeters(slice, options_for(3));
  ASSERT_EQ(islands.size(), 1u);
  ASSERT_EQ(islands[0].loops.size(), 6u) << "3 loops around the contour, 3 around the hole";
  for (const PerimeterLoop& loop : islands[0].loops) {
    for (const Point& p : loop.polygon) {
      ASSERT_TRUE(contains(slice, p)) << "loop point outside the slice";
      const double d = distance_to_boundary(slice, p) / kUnitsPerMm;
      const double expected = 0.225 + loop.depth * line_spacing_mm(0.45, 0.2);
      if (loop.is_hole) {  // around the hole's convex corners a mitered loop is sqrt(2) further
        EXPECT_GE(d, expected - 0.01) << "depth " << loop.depth;
        EXPECT_LE(d, expected * std::sqrt(2.0) + 0.01) << "depth " << loop.depth;
      } else {
        EXPECT_NEAR(d, expected, 0.01) << "depth " << loop.depth;
      }
    }
    EXPECT_EQ(area_mm2(loop.polygon) > 0, !loop.is_hole) << "contour loops CCW, hole loops CW";
  }
}

TEST(Perimeters, FillAreaIsInsideTheInnermostLoop) {
  const auto islands = generate_perimeters({rectangle(0, 0, 20, 20)}, options_for(2));
  // The first loop reaches half a spacing past its centre at w/2, the second a full spacing more.
  const double inset = 0.225 + 1.5 * line_spacing_mm(0.45, 0.2);
  // Offsets round to whole micrometres: 0.2 mm^2 is 3 um along the 73 mm outline.
  EXPECT_NEAR(area_mm2(islands[0].fill_area), std::pow(20.0 - 2 * inset, 2), 0.2);
}

TEST(Perimeters, NarrowStripGetsGapFillInsideIt) {
  const ExPolygons strip = {rectangle(0, 0, 20, 1.2)};
  const auto islands = generate_perimeters(strip, options_for(2));
  ASSERT_FALSE(islands[0].gap_fill.empty()) << "a 1.2 mm strip leaves a gap too narrow for a second loop";
  for (const GapFillLine& gap : islands[0].gap_fill) {
    EXPECT_GT(gap.width_mm, 0.09);
    EXPECT_LE(gap.width_mm, 0.45);
    EXPECT_GT(length_mm(gap.line, false), 10.0);
    for (const Point& p : gap.line) EXPECT_TRUE(contains(strip, p));
  }
}

TEST(Perimeters, ZeroPerimetersLeaveTheWholeIslandToFill) {
  const auto islands = generate_perimeters({rectangle(0, 0, 10, 10)}, options_for(0));
  EXPECT_TRUE(islands[0].loops.empty());
  EXPECT_NEAR(area_mm2(islands[0].fill_area), 100.0, 1e-6);
}

// Patterns x densities: every fill point inside the area, the line length right for the density.
class FillTable : public ::testing::TestWithParam<std::tuple<InfillPattern, double>> {};

TEST_P(FillTable, InfillStaysInsideItsRegionAtTheRequestedDensity) {
  const auto [pattern, density] = GetParam();
  // Large enough that the first ring of a concentric fill (always at the edge) weighs little.
  ExPolygon big = rectangle(0, 0, 60, 60);
  big.holes.push_back({scaled_point(20, 20), scaled_point(20, 40), scaled_point(40, 40), scaled_point(40, 20)});
  const ExPolygons area = {big};
  FillOptions options;
  options.pattern = pattern;
  options.density = density;
  options.spacing = scaled(0.45);
  const FillPaths paths = fill_area(area, options);
  const ExPolygons tolerance_area = offset_ex(area, 2);
  double length = 0.0;
  for (const Polyline& line : paths.lines) {
    length += length_mm(line, false);
    for (const Point& p : line) ASSERT_TRUE(contains(tolerance_area, p)) << "fill point outside its region";
  }
  for (const Polygon& loop : paths.loops) {
    length += length_mm(loop, true);
    for (const Point& p : loop) ASSERT_TRUE(contains(tolerance_area, p));
  }
  // Line length x spacing covers density x area (zig-zag links and offsets add a little).
  const double covered = length * 0.45 / area_mm2(area);
  EXPECT_NEAR(covered, density, 0.12 * density + 0.02) << "density " << density;
}

INSTANTIATE_TEST_SUITE_P(PatternsAndDensities, FillTable,
                         ::testing::Combine(::testing::Values(InfillPattern::Rectilinear, InfillPattern::Grid,
                                                              InfillPattern::Concentric),
                                            ::testing::Values(0.1, 0.2, 0.5, 1.0)));

TEST(Fill, RectilinearAlternatesItsDirectionBetweenLayers) {
  ToolpathOptions options;
  options.perimeters = 0;
  Layer even{2, 0.4, 0.6, 0.5}, odd{3, 0.6, 0.8, 0.7};
  IslandPerimeters island;
  island.island = rectangle(0, 0, 20, 20);
  island.fill_area = {island.island};
  LayerSurfaces surfaces;
  surfaces.internal_solid = {island.island};
  auto direction = [&](const Layer& layer) {
    const auto paths = build_island_paths(layer, {island}, surfaces, options);
    const Polyline& line = paths[0].fills.front().points;
    return std::atan2(static_cast<double>(line[1].Y - line[0].Y), static_cast<double>(line[1].X - line[0].X));
  };
  const double a = direction(even), b = direction(odd);
  EXPECT_NEAR(std::abs(std::cos(a - b)), 0.0, 1e-3) << "solid layers cross at 90 degrees";
}

TEST(Fill, SolidFillVolumeMatchesTheAreaTimesHeight) {
  // 100 % solid over a 20 x 20 fill area: length x spacing x height = area x height within 3 %.
  ToolpathOptions options;
  Layer layer{1, 0.3, 0.5, 0.4};
  IslandPerimeters island;
  island.island = rectangle(0, 0, 20, 20);
  island.fill_area = {island.island};
  LayerSurfaces surfaces;
  surfaces.internal_solid = {island.island};
  const auto paths = build_island_paths(layer, {island}, surfaces, options);
  double length = 0.0;
  for (const PlanarPath& p : paths[0].fills) length += length_mm(p.points, p.closed);
  const double volume = length * line_spacing_mm(0.45, 0.2) * 0.2;
  EXPECT_NEAR(volume, 400.0 * 0.2, 0.03 * 400.0 * 0.2);
}

TEST(SkirtBrim, SkirtKeepsItsDistanceAndBrimTouchesThePart) {
  const ExPolygons part = {rectangle(50, 50, 20, 20)};
  const Polygons skirt = make_skirt(part, 2, scaled(6.0), scaled(0.45));
  ASSERT_EQ(skirt.size(), 2u);
  for (const Point& p : skirt[0]) {
    EXPECT_GE(distance_to_boundary(part, p) / kUnitsPerMm, 6.0 + 0.2);
    EXPECT_FALSE(contains(part, p));
  }
  const Polygons brim = make_brim(part, scaled(3.0), scaled(0.45), scaled(0.45));
  EXPECT_GE(brim.size(), 6u);
  for (const Point& p : brim[0]) {  // mitered corners sit sqrt(2) further out than the edges
    const double d = distance_to_boundary(part, p) / kUnitsPerMm;
    EXPECT_GE(d, 0.225 - 0.01);
    EXPECT_LE(d, 0.225 * std::sqrt(2.0) + 0.01);
  }
}

TEST(Ordering, NearestNeighbourShortensTravelAndReversesPaths) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(0.0, 100.0);
  std::vector<PlanarPath> paths;
  for (int i = 0; i < 200; ++i) {
    const double x = coordinate(random), y = coordinate(random);
    paths.push_back({ExtrusionRole::InternalInfill, {scaled_point(x, y), scaled_point(x + 1, y)}, false, 0.45});
  }
  auto travel = [](const std::vector<PlanarPath>& order) {
    double sum = 0.0;
    Point at(0, 0);
    for (const PlanarPath& p : order) {
      sum += std::hypot(static_cast<double>(p.points.front().X - at.X), static_cast<double>(p.points.front().Y - at.Y));
      at = p.points.back();
    }
    return sum / kUnitsPerMm;
  };
  const double before = travel(paths);
  Point position(0, 0);
  std::vector<PlanarPath> ordered = paths;
  order_nearest(ordered, position, SeamOptions{});
  ASSERT_EQ(ordered.size(), paths.size());
  EXPECT_LT(travel(ordered), 0.25 * before);
  int reversed = 0;
  for (const PlanarPath& p : ordered) reversed += p.points.front().X > p.points.back().X ? 1 : 0;
  EXPECT_GT(reversed, 0) << "open paths may be printed backwards";
}

TEST(Ordering, AlignedSeamsStartAtTheVertexNearestTheReference) {
  SeamOptions seam;
  seam.position = SeamPosition::Aligned;
  seam.aligned_reference = scaled_point(100, 100);
  std::vector<PlanarPath> loops = {{ExtrusionRole::ExternalPerimeter, rectangle(0, 0, 10, 10).contour, true, 0.45}};
  Point position(0, 0);
  order_nearest(loops, position, seam);
  EXPECT_EQ(loops[0].points.front(), scaled_point(10, 10));
  EXPECT_EQ(loops[0].points.back(), loops[0].points.front()) << "a loop closes on its seam";
}

}  // namespace
}  // namespace nps
