// Tests of the polygon operations: booleans, offsets, clipping, simplification.
#include <gtest/gtest.h>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {
namespace {

Polygon square(double x0, double y0, double side) {
  return {scaled_point(x0, y0), scaled_point(x0 + side, y0), scaled_point(x0 + side, y0 + side),
          scaled_point(x0, y0 + side)};
}

TEST(PolygonOps, SquareWithHoleHasTheRightAreaAndOrientation) {
  Polygon hole = square(5, 5, 10);
  const ExPolygons ring = diff_ex({{square(0, 0, 20), {}}}, {{hole, {}}});
  ASSERT_EQ(ring.size(), 1u);
  ASSERT_EQ(ring[0].holes.size(), 1u);
  EXPECT_GT(area_mm2(ring[0].contour), 0.0);
  EXPECT_LT(area_mm2(ring[0].holes[0]), 0.0);
  EXPECT_NEAR(area_mm2(ring), 300.0, 1e-6);
  EXPECT_TRUE(contains(ring, scaled_point(2, 2)));
  EXPECT_FALSE(contains(ring, scaled_point(10, 10)));
}

TEST(PolygonOps, OffsetOfASquareMovesEveryEdge) {
  const ExPolygons grown = offset_ex({{square(0, 0, 20), {}}}, scaled(1.0));
  EXPECT_NEAR(area_mm2(grown), 22.0 * 22.0, 1e-3);
  const ExPolygons shrunk = offset_ex({{square(0, 0, 20), {}}}, -scaled(1.0));
  EXPECT_NEAR(area_mm2(shrunk), 18.0 * 18.0, 1e-3);
}

TEST(PolygonOps, PolylinesAreClippedToTheArea) {
  const Polylines inside = intersection_pl({{scaled_point(-5, 10), scaled_point(25, 10)}},
                                           {{square(0, 0, 20), {}}});
  ASSERT_EQ(inside.size(), 1u);
  EXPECT_NEAR(length_mm(inside[0], false), 20.0, 1e-6);
}

TEST(PolygonOps, DouglasPeuckerDropsPointsWithinTheTolerance) {
  Polyline line;
  for (int i = 0; i <= 100; ++i) line.push_back(scaled_point(i * 0.1, (i % 2) * 0.005));
  const Polyline simple = simplify_polyline(line, scaled(0.01));
  EXPECT_EQ(simple.size(), 2u);
  EXPECT_EQ(simple.front(), line.front());
  EXPECT_EQ(simple.back(), line.back());
  Polyline corner = {scaled_point(0, 0), scaled_point(5, 0), scaled_point(5, 5)};
  EXPECT_EQ(simplify_polyline(corner, scaled(0.01)).size(), 3u) << "a real corner stays";
}

TEST(PolygonOps, ConvexHullOfScatteredPointsIsTheirBoundingSquare) {
  Polygon points = square(0, 0, 10);
  points.push_back(scaled_point(5, 5));
  points.push_back(scaled_point(2, 7));
  const Polygon hull = convex_hull(points);
  EXPECT_EQ(hull.size(), 4u);
  EXPECT_NEAR(area_mm2(hull), 100.0, 1e-6);
}

}  // namespace
}  // namespace nps
