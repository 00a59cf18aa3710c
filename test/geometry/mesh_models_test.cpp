// Tests that every procedural model is closed, outward oriented, placed at the origin and the right size.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "support/mesh_models.hpp"

namespace nps {
namespace {

struct ModelCase {
  std::string name;
  std::function<TriangleMesh()> make;
  Vec3 size;
  double volume;
};

const double kPi = M_PI;

std::vector<ModelCase> model_cases() {
  const double tan5 = std::tan(5.0 * kPi / 180.0);
  const double tan30 = std::tan(30.0 * kPi / 180.0);
  const double cap_rise = std::sqrt(220.0 * 220.0) - std::sqrt(220.0 * 220.0 - 2.0 * 25.0 * 25.0);
  return {
      {"box", [] { return models::make_box(Vec3(10, 20, 30)); }, Vec3(10, 20, 30), 6000.0},
      {"cylinder", [] { return models::make_cylinder(10, 0, 5, 256); }, Vec3(20, 20, 5), kPi * 100 * 5},
      {"cylinder_with_hole", [] { return models::make_cylinder(10, 4, 5, 256); }, Vec3(20, 20, 5), kPi * 84 * 5},
      {"quarter_sphere", [] { return models::make_quarter_sphere(40, 3800); }, Vec3(80, 40, 40), kPi * 64000 / 3},
      {"tilted_box", [] { return models::make_tilted_box(40, 10, 5); }, Vec3(40, 40, 10 + 40 * tan5),
       40 * 40 * (10 + 20 * tan5)},
      {"sphere_cap_block", [] { return models::make_sphere_cap_block(220, 50, 5, 50); },
       Vec3(50, 50, 5 + cap_rise), -1},
      {"sincos_waves", [] { return models::make_sincos_waves(40, 4, 10, 40, 80); }, Vec3(40, 40, -1), 40 * 40 * 10},
      {"ramp_30", [] { return models::make_ramp(30, 40, 20, 2); }, Vec3(40, 20, 2 + 40 * tan30),
       20 * 40 * (2 + 20 * tan30)},
      {"ramp_sharp_edge", [] { return models::make_ramp(10, 40, 20, 0); }, Vec3(40, 20, -1), -1},
  };
}

class EveryModel : public ::testing::TestWithParam<ModelCase> {};

TEST_P(EveryModel, IsWatertightAndConsistentlyOutward) {
  const ModelCase& model = GetParam();
  const TriangleMesh mesh = model.make();
  MeshReport report;
  const TriangleMesh rebuilt = build_mesh(models::to_facet_soup(mesh), &report);
  EXPECT_EQ(report.open_edges, 0u) << model.name;
  EXPECT_EQ(report.non_manifold_edges, 0u) << model.name;
  EXPECT_EQ(report.flipped_facets, 0u) << model.name;
  EXPECT_EQ(report.normals_recomputed, 0u) << model.name << " normals disagree with the winding";
  EXPECT_GT(mesh.volume(), 0.0) << model.name << " is inside out";
  EXPECT_EQ(rebuilt.facet_count(), mesh.facet_count());
}

TEST_P(EveryModel, StandsOnTheBedAtTheOriginWithItsSize) {
  const ModelCase& model = GetParam();
  const BoundingBox3 box = model.make().bounds();
  EXPECT_NEAR(box.min.x(), 0.0, 1e-5) << model.name;
  EXPECT_NEAR(box.min.y(), 0.0, 1e-5) << model.name;
  EXPECT_NEAR(box.min.z(), 0.0, 1e-5) << model.name;
  for (int k = 0; k < 3; ++k)
    if (model.size[k] > 0) EXPECT_NEAR(box.size()[k], model.size[k], 1e-4 * model.size[k]) << model.name << " axis " << k;
}

TEST_P(EveryModel, VolumeMatchesTheIdealShapeWithinOnePercent) {
  const ModelCase& model = GetParam();
  if (model.volume < 0) GTEST_SKIP() << "no closed-form volume for " << model.name;
  EXPECT_NEAR(model.make().volume(), model.volume, 0.01 * model.volume) << model.name;
}

INSTANTIATE_TEST_SUITE_P(Models, EveryModel, ::testing::ValuesIn(model_cases()),
                         [](const ::testing::TestParamInfo<ModelCase>& info) { return info.param.name; });

TEST(QuarterSphere, FacetCountIsWithinTenPercentOfTheTarget) {
  for (int target : {500, 3800, 20000}) {
    const double count = static_cast<double>(models::make_quarter_sphere(40, target).facet_count());
    EXPECT_NEAR(count, target, 0.1 * target) << "target " << target;
  }
}

TEST(QuarterSphere, SectionAreaIsHalfADiscOfTheSectionRadius) {
  EXPECT_NEAR(models::quarter_sphere_section_area(40, 0), kPi * 1600 / 2, 1e-9);
  EXPECT_NEAR(models::quarter_sphere_section_area(40, 24), kPi * (1600 - 576) / 2, 1e-9);
  EXPECT_EQ(models::quarter_sphere_section_area(40, 41), 0.0);
  EXPECT_EQ(models::quarter_sphere_section_area(40, -1), 0.0);
}

TEST(QuarterSphere, DomePointsLieOnTheSphere) {
  const TriangleMesh mesh = models::make_quarter_sphere(40, 3800);
  const Vec3 centre(40, 0, 0);
  for (const Vec3& v : mesh.vertices) {
    EXPECT_GE(v.y(), 0.0);
    EXPECT_LE((v - centre).norm(), 40.0 + 1e-4);
  }
}

}  // namespace
}  // namespace nps
