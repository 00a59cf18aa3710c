// End-to-end tests of the URDF head: what the real head can print that the cone cannot tell,
// the gantry rods, and that FCL's review of the toolpaths agrees with what was kept.
#include <gtest/gtest.h>

#include <string>

#include "nonplanar_slicer/pipeline/head_review.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "support/input_error_expectation.hpp"
#include "support/mesh_models.hpp"

namespace nps {
namespace {

// 'a' and 'b' (moved by 'offset') as one mesh of two closed shells.
TriangleMesh combine(const TriangleMesh& a, const TriangleMesh& b, const Vec3& offset) {
  FacetSoup soup = models::to_facet_soup(a);
  const FacetSoup more = models::to_facet_soup(b);
  for (std::size_t i = 0; i < more.facets.size(); ++i) {
    auto facet = more.facets[i];
    for (Vec3f& corner : facet) corner += offset.cast<float>();
    soup.facets.push_back(facet);
    soup.normals.push_back(more.normals[i]);
  }
  MeshReport report;
  return build_mesh(soup, &report);
}

// An 8 degree ramp rising along +X (45 mm long, 20 wide, rising 6.3 mm) with a 25 mm tall wall
// 8 mm before its low end (clear of the heater block, within the fan shroud's reach): the wall
// stands on the ramp's -X side.
TriangleMesh ramp_with_wall() {
  return combine(models::make_box(Vec3(2, 20, 25)), models::make_ramp(8.0, 45.0, 20.0, 2.0), Vec3(10, 0, 0));
}

PrintConfig urdf_config() {
  PrintConfig c;
  c.collision_model = CollisionModel::Urdf;
  c.printhead_urdf = "urdf/ultimaker2.urdf";
  return c;
}

const NonplanarSurface* sloped_surface(const SliceResult& r) {
  for (const NonplanarSurface& s : r.surfaces) {
    if (s.z_max_mm - s.z_min_mm > 3.0) return &s;
  }
  return nullptr;
}

// A slicer that also runs the FCL review of the toolpaths (it runs when the printed volume is
// wanted), so its collisions can be asked.
Slicer reviewing_slicer(const PrintConfig& config) {
  Slicer slicer(config, NPS_SOURCE_DIR);
  slicer.keep_printed_volume(1.0);
  return slicer;
}

TEST(HeadReview, FanShroudFacingAwayFromAWallPrintsButFacingItDoesNot) {
  const Slicer slicer = reviewing_slicer(urdf_config());
  // The Ultimaker 2's fan shroud sticks out on +X: with the wall on -X it faces away.
  const SliceResult away = slicer.plan(ramp_with_wall());
  const NonplanarSurface* a = sloped_surface(away);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->verdict, SurfaceVerdict::Accepted) << a->reason;
  EXPECT_TRUE(away.head_collisions.empty()) << describe(away.head_collisions.front());

  PrintConfig turned = urdf_config();
  turned.rotation_deg = {0, 0, 180};  // the same part, the wall now on +X
  const SliceResult facing = reviewing_slicer(turned).plan(ramp_with_wall());
  const NonplanarSurface* f = sloped_surface(facing);
  ASSERT_NE(f, nullptr);
  EXPECT_NE(f->verdict, SurfaceVerdict::Accepted) << "the shroud would hit the wall";
  EXPECT_NE(f->reason.find("fan_shroud"), std::string::npos) << f->reason;
  // What was kept, FCL finds clear too.
  for (const HeadCollision& hit : facing.head_collisions) ADD_FAILURE() << describe(hit);

  // The cone cannot tell the two apart: it rejects or clips both alike.
  PrintConfig cone = urdf_config();
  cone.collision_model = CollisionModel::Cone;
  PrintConfig cone_turned = cone;
  cone_turned.rotation_deg = {0, 0, 180};
  // The results are kept: the surfaces point into them.
  const SliceResult cone_result = Slicer(cone).plan(ramp_with_wall());
  const SliceResult cone_turned_result = Slicer(cone_turned).plan(ramp_with_wall());
  const NonplanarSurface* ca = sloped_surface(cone_result);
  const NonplanarSurface* cb = sloped_surface(cone_turned_result);
  ASSERT_NE(ca, nullptr);
  ASSERT_NE(cb, nullptr);
  EXPECT_EQ(ca->verdict, cb->verdict);
}

TEST(HeadReview, SurfaceTallerThanTheGantryRodsClearanceIsNotPrintedWhole) {
  PrintConfig c = urdf_config();
  c.nonplanar_max_height_mm = 60.0;
  c.nonplanar_max_angle_deg = 25.0;
  c.rotation_deg = {0, 0, 180};  // rising towards -X: the fan shroud (on +X) looks downhill
  // A narrow 20 degree ramp rising 40 mm over 110: printing its foot, the rods 35 mm above the
  // tip would sweep through the top of the ramp printed before, far beyond the rest of the head.
  const SliceResult r = reviewing_slicer(c).plan(models::make_ramp(20.0, 110.0, 3.0, 2.0));
  const NonplanarSurface* s = sloped_surface(r);
  ASSERT_NE(s, nullptr);
  EXPECT_NE(s->verdict, SurfaceVerdict::Accepted) << s->reason;
  // The Ultimaker 2's rods hang on its carriages ('y_carriage' carries the rod along X).
  EXPECT_NE(s->reason.find("carriage"), std::string::npos) << "a gantry rod must be among the links that hit: "
                                                          << s->reason;
  for (const HeadCollision& hit : r.head_collisions) ADD_FAILURE() << describe(hit);
}

TEST(HeadReview, FclFindsNoCollisionInWhatTheReachabilityCheckKeptOnTheThesisModels) {
  PrintConfig c;
  c.collision_model = CollisionModel::Both;
  c.printhead_urdf = "urdf/ultimaker2.urdf";
  for (const TriangleMesh& mesh : {models::make_tilted_box(40.0, 10.0, 5.0), models::make_quarter_sphere(40.0, 3800),
                                   models::make_sphere_cap_block(220.0, 50.0, 5.0, 40)}) {
    const SliceResult r = reviewing_slicer(c).plan(mesh);
    for (const HeadCollision& hit : r.head_collisions) ADD_FAILURE() << describe(hit);
    EXPECT_GE(r.reachability_passes, 1);
  }
}

TEST(HeadReview, ProfileWithoutAUrdfIsAClearErrorWhenTheUrdfCheckIsAsked) {
  PrintConfig c = urdf_config();
  c.printhead_urdf = "";
  EXPECT_TRUE(testing::throws_input_error([&] { Slicer slicer(c, NPS_SOURCE_DIR); }, {"printhead_urdf"}));
  c.printhead_urdf = "urdf/no_such_printer.urdf";
  EXPECT_TRUE(testing::throws_input_error([&] { Slicer slicer(c, NPS_SOURCE_DIR); }, {"no_such_printer.urdf"}));
  c.printhead_urdf = "";
  c.collision_model = CollisionModel::Cone;
  EXPECT_NO_THROW(Slicer slicer(c, NPS_SOURCE_DIR));
}

}  // namespace
}  // namespace nps
