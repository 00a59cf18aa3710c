// Tests of layer planning and mesh slicing: layer heights, areas against analytic sections.
#include <gtest/gtest.h>

#include <cmath>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"
#include "nonplanar_slicer/slicing/slice_mesh.hpp"
#include "support/mesh_models.hpp"

namespace nps {
namespace {

TEST(PlanLayers, FirstLayerHasItsOwnHeightAndTheRestAreUniform) {
  const std::vector<Layer> layers = plan_layers(20.0, 0.3, 0.2);
  ASSERT_EQ(layers.size(), 100u);  // 0.3 + 98 * 0.2 = 19.9, then a thin 0.1 mm top layer
  EXPECT_DOUBLE_EQ(layers[0].bottom_z_mm, 0.0);
  EXPECT_DOUBLE_EQ(layers[0].top_z_mm, 0.3);
  for (std::size_t i = 1; i + 1 < layers.size(); ++i) {
    EXPECT_NEAR(layers[i].height_mm(), 0.2, 1e-9) << "layer " << i;
  }
  for (std::size_t i = 1; i < layers.size(); ++i) {
    EXPECT_DOUBLE_EQ(layers[i].bottom_z_mm, layers[i - 1].top_z_mm);
    EXPECT_NEAR(layers[i].slice_z_mm, layers[i].bottom_z_mm + layers[i].height_mm() / 2, 1e-9);
  }
  EXPECT_DOUBLE_EQ(layers.back().top_z_mm, 20.0) << "the last layer must end at the part's top";
  EXPECT_NEAR(layers.back().height_mm(), 0.1, 1e-9);
}

TEST(PlanLayers, RemainderOfAQuarterLayerOrMoreGetsAThinLayer) {
  const std::vector<Layer> layers = plan_layers(1.0, 0.3, 0.3);  // 0.3 0.6 0.9 + 0.1
  ASSERT_EQ(layers.size(), 4u);
  EXPECT_NEAR(layers.back().height_mm(), 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(layers.back().top_z_mm, 1.0);
}

TEST(PlanLayers, PartThinnerThanTheFirstLayerIsOneLayer) {
  const std::vector<Layer> layers = plan_layers(0.2, 0.3, 0.2);
  ASSERT_EQ(layers.size(), 1u);
  EXPECT_DOUBLE_EQ(layers[0].top_z_mm, 0.2);
}

TEST(SliceMesh, CubeSlicesAreItsSquare) {
  const TriangleMesh cube = models::make_box(Vec3(20, 20, 20));
  const std::vector<ExPolygons> slices = slice_mesh(cube, {0.1, 5.0, 19.9});
  for (const ExPolygons& s : slices) {
    ASSERT_EQ(s.size(), 1u);
    EXPECT_TRUE(s[0].holes.empty());
    EXPECT_NEAR(area_mm2(s), 400.0, 1e-3);
    EXPECT_GT(area_mm2(s[0].contour), 0.0) << "contours are counter-clockwise";
  }
}

TEST(SliceMesh, PlaneThroughVerticesAndEdgesGivesTheSameLoopAsJustAbove) {
  // The cube's top and bottom vertices lie exactly on z = 0 and z = 20; every wall edge at
  // z = 0 lies in the plane.
  const TriangleMesh cube = models::make_box(Vec3(20, 20, 20));
  const std::vector<ExPolygons> on = slice_mesh(cube, {0.0, 20.0});
  EXPECT_NEAR(area_mm2(on[0]), 400.0, 1e-3) << "plane through the bottom vertices and edges";
  EXPECT_TRUE(on[1].empty()) << "a plane through the top face has nothing above it";
  // Quarter sphere: planes at the exact height of a ring of vertices.
  const TriangleMesh dome = models::make_quarter_sphere(40.0, 3800);
  std::vector<double> vertex_heights;
  for (const Vec3& v : dome.vertices) {
    if (v.z() > 1.0 && v.z() < 39.0) vertex_heights.push_back(v.z());
  }
  ASSERT_FALSE(vertex_heights.empty());
  std::sort(vertex_heights.begin(), vertex_heights.end());
  const double z = vertex_heights[vertex_heights.size() / 2];
  const std::vector<ExPolygons> at = slice_mesh(dome, {z, z + 1e-7});
  ASSERT_EQ(at[0].size(), 1u);
  EXPECT_NEAR(area_mm2(at[0]), area_mm2(at[1]), 1e-3 * area_mm2(at[1]));
}

TEST(SliceMesh, QuarterSphereAreaMatchesTheAnalyticSectionWithinHalfAPercent) {
  // Fine enough that chords lose less than 0.5 % of the circle's area.
  const TriangleMesh dome = models::make_quarter_sphere(40.0, 60000);
  const std::vector<double> heights = {0.15, 5.0, 10.0, 20.0, 30.0};
  const std::vector<ExPolygons> slices = slice_mesh(dome, heights);
  for (std::size_t i = 0; i < heights.size(); ++i) {
    const double expected = models::quarter_sphere_section_area(40.0, heights[i]);
    EXPECT_NEAR(area_mm2(slices[i]), expected, 0.005 * expected) << "z = " << heights[i];
  }
}

TEST(SliceMesh, CylinderWithHoleGivesAContourWithAClockwiseHole) {
  const TriangleMesh tube = models::make_cylinder(10.0, 4.0, 10.0, 720);
  const std::vector<ExPolygons> slices = slice_mesh(tube, {5.0});
  ASSERT_EQ(slices[0].size(), 1u);
  ASSERT_EQ(slices[0][0].holes.size(), 1u);
  EXPECT_LT(area_mm2(slices[0][0].holes[0]), 0.0) << "holes are clockwise";
  const double expected = M_PI * (100.0 - 16.0);
  EXPECT_NEAR(area_mm2(slices[0]), expected, 0.005 * expected);
}

TEST(SliceMesh, SlicingIsDeterministic) {
  const TriangleMesh dome = models::make_quarter_sphere(40.0, 3800);
  std::vector<double> heights;
  for (double z = 0.1; z < 40; z += 0.3) heights.push_back(z);
  EXPECT_EQ(slice_mesh(dome, heights).size(), heights.size());
  const auto a = slice_mesh(dome, heights), b = slice_mesh(dome, heights);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size());
    for (std::size_t j = 0; j < a[i].size(); ++j) EXPECT_EQ(a[i][j].contour, b[i][j].contour);
  }
}

TEST(SliceMesh, SmallHoleInTheMeshIsClosedAndReported) {
  TriangleMesh rod = models::make_cylinder(10.0, 0.0, 10.0, 720);
  const double full = area_mm2(slice_mesh(rod, {5.0})[0]);
  // Drop one wall facet (0.09 mm wide): the slice chain through it stays open and is closed.
  for (std::size_t f = 0; f < rod.facets.size(); ++f) {
    if (std::abs(rod.facet_normals[f].z()) < 1e-6) {
      rod.facets.erase(rod.facets.begin() + static_cast<long>(f));
      rod.facet_normals.erase(rod.facet_normals.begin() + static_cast<long>(f));
      break;
    }
  }
  SliceReport report;
  const std::vector<ExPolygons> slices = slice_mesh(rod, {5.0}, &report);
  EXPECT_EQ(report.open_chains_closed, 1u);
  EXPECT_NEAR(area_mm2(slices[0]), full, 1e-3 * full);
}

}  // namespace
}  // namespace nps
