// Tests of place_mesh: parts land centred on the bed, on z = 0, scaled and rotated as asked.
#include <gtest/gtest.h>

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "support/input_error_expectation.hpp"
#include "support/mesh_models.hpp"

namespace nps {
namespace {

const Vec2 kBed(200.0, 100.0);

void expect_near(const Vec3& expected, const Vec3& actual, const char* what) {
  EXPECT_LT((expected - actual).norm(), 1e-9) << what << ": expected " << expected.transpose() << ", got "
                                              << actual.transpose();
}

TEST(PlaceMesh, CentredPartSitsInTheBedMiddleOnZeroHeight) {
  TriangleMesh box = models::make_box(Vec3(10, 20, 30));
  for (Vec3& v : box.vertices) v += Vec3(-50, 7, 12);
  place_mesh(box, Placement{}, kBed);
  expect_near(Vec3(95, 40, 0), box.bounds().min, "min corner");
  expect_near(Vec3(105, 60, 30), box.bounds().max, "max corner");
}

TEST(PlaceMesh, ScaledAndRotatedBoxHasTheRightBounds) {
  TriangleMesh box = models::make_box(Vec3(10, 20, 30));
  Placement placement;
  placement.scale = 2.0;
  placement.rotation_deg = Vec3(0, 0, 90);  // 20 x 40 x 60 turned a quarter about z: 40 x 20 x 60
  place_mesh(box, placement, kBed);
  expect_near(Vec3(80, 40, 0), box.bounds().min, "min corner");
  expect_near(Vec3(120, 60, 60), box.bounds().max, "max corner");
  EXPECT_NEAR(box.volume(), 8.0 * 6000.0, 1e-6);
}

TEST(PlaceMesh, RotationsApplyXThenYThenZ) {
  TriangleMesh box = models::make_box(Vec3(10, 20, 30));
  Placement placement;
  placement.rotation_deg = Vec3(90, 90, 0);
  placement.center_on_bed = false;
  place_mesh(box, placement, kBed);
  // About x: (10, 20, 30) -> (10, 30, 20); then about y: (20, 30, 10).
  expect_near(Vec3(20, 30, 10), box.bounds().size(), "size");
}

TEST(PlaceMesh, TranslationIsUsedWhenNotCentredButThePartStillRestsOnTheBed) {
  TriangleMesh box = models::make_box(Vec3(10, 20, 30));
  Placement placement;
  placement.center_on_bed = false;
  placement.translation_mm = Vec3(5, 6, 100);
  place_mesh(box, placement, kBed);
  expect_near(Vec3(5, 6, 0), box.bounds().min, "min corner");
}

TEST(PlaceMesh, NormalsFollowTheRotation) {
  TriangleMesh ramp = models::make_ramp(30.0, 40.0, 20.0, 2.0);
  Placement placement;
  placement.rotation_deg = Vec3(180, 0, 0);
  place_mesh(ramp, placement, kBed);
  for (std::size_t f = 0; f < ramp.facet_count(); ++f) {
    const Vec3 a = ramp.corner(f, 0), b = ramp.corner(f, 1), c = ramp.corner(f, 2);
    EXPECT_GT(ramp.facet_normals[f].dot((b - a).cross(c - a)), 0.0) << "facet " << f;
  }
  EXPECT_GT(ramp.volume(), 0.0);
}

TEST(PlaceMesh, NonPositiveScaleIsRejected) {
  TriangleMesh box = models::make_box(Vec3(1, 1, 1));
  Placement placement;
  placement.scale = 0.0;
  EXPECT_TRUE(testing::throws_input_error([&] { place_mesh(box, placement, kBed); }, {"scale", "greater than 0"}));
}

}  // namespace
}  // namespace nps
