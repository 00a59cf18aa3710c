// Tests the shape-to-FCL conversion: right FCL types in millimetres, and the shipped heads collide where their parts are.
#include "nonplanar_slicer/collision/fcl_geometry.hpp"

#include <gtest/gtest.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "nonplanar_slicer/collision/printer_model.hpp"
#include "nonplanar_slicer/common/error.hpp"

namespace nps {
namespace {

const std::string kSourceDir = NPS_SOURCE_DIR;
const std::string kNozzleMesh = kSourceDir + "/urdf/meshes/ultimaker2_nozzle.stl";

PrinterModel load_printer(const std::string& name) {
  return PrinterModel::from_urdf_file(kSourceDir + "/urdf/" + name + ".urdf", kSourceDir);
}

fcl::Transform3d to_fcl(const Eigen::Isometry3d& pose) {
  fcl::Transform3d transform = fcl::Transform3d::Identity();
  transform.linear() = pose.linear();
  transform.translation() = pose.translation();
  return transform;
}

// An axis-aligned block of printed material spanning 'min' to 'max' (mm, bed frame).
fcl::CollisionObjectd material_block(const Vec3& min, const Vec3& max) {
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = (min + max) / 2;
  return fcl::CollisionObjectd(std::make_shared<fcl::Boxd>(max - min), pose);
}

// The names of the links of 'printer' (tip at 'tip') that touch 'material'.
std::set<std::string> links_touching(const PrinterModel& printer, const Vec3& tip, const fcl::CollisionObjectd& material) {
  std::set<std::string> touching;
  const std::vector<Eigen::Isometry3d> poses = printer.link_poses(tip);
  for (std::size_t i = 0; i < printer.links().size(); ++i)
    for (const CollisionShape& shape : printer.links()[i].shapes) {
      const fcl::CollisionObjectd part(to_fcl_geometry(shape), to_fcl(poses[i] * shape.origin));
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      if (fcl::collide(&part, &material, request, result) > 0) touching.insert(printer.links()[i].name);
    }
  return touching;
}

std::string joined(const std::set<std::string>& names) {
  std::string text = "{";
  for (const std::string& name : names) text += " " + name;
  return text + " }";
}

CollisionShape nozzle_mesh_shape(const Vec3& scale = Vec3::Ones()) {
  CollisionShape shape;
  shape.type = CollisionShape::Type::Mesh;
  shape.mesh_path = kNozzleMesh;
  shape.mesh_scale = scale;
  return shape;
}

TEST(FclGeometry, EachShapeTypeBecomesItsFclPrimitiveInMillimetres) {
  CollisionShape box;
  box.type = CollisionShape::Type::Box;
  box.box_size_mm = Vec3(40.0, 30.0, 16.0);
  const auto fcl_box = std::dynamic_pointer_cast<fcl::Boxd>(to_fcl_geometry(box));
  ASSERT_TRUE(fcl_box);
  EXPECT_TRUE(fcl_box->side.isApprox(box.box_size_mm));

  CollisionShape cylinder;
  cylinder.type = CollisionShape::Type::Cylinder;
  cylinder.radius_mm = 3.0;
  cylinder.length_mm = 300.0;
  const auto fcl_cylinder = std::dynamic_pointer_cast<fcl::Cylinderd>(to_fcl_geometry(cylinder));
  ASSERT_TRUE(fcl_cylinder);
  EXPECT_DOUBLE_EQ(fcl_cylinder->radius, 3.0);
  EXPECT_DOUBLE_EQ(fcl_cylinder->lz, 300.0);

  CollisionShape sphere;
  sphere.type = CollisionShape::Type::Sphere;
  sphere.radius_mm = 2.5;
  const auto fcl_sphere = std::dynamic_pointer_cast<fcl::Sphered>(to_fcl_geometry(sphere));
  ASSERT_TRUE(fcl_sphere);
  EXPECT_DOUBLE_EQ(fcl_sphere->radius, 2.5);

  const auto mesh = std::dynamic_pointer_cast<fcl::BVHModel<fcl::OBBRSSd>>(to_fcl_geometry(nozzle_mesh_shape()));
  ASSERT_TRUE(mesh);
  EXPECT_GT(mesh->num_tris, 0);
}

TEST(FclGeometry, NozzleMeshInMetresBecomesMillimetresAndFollowsTheUrdfScale) {
  const auto plain = to_fcl_geometry(nozzle_mesh_shape());
  EXPECT_NEAR(plain->aabb_local.min_.z(), 0.0, 1e-6);
  EXPECT_NEAR(plain->aabb_local.max_.z(), 3.5, 1e-4) << "the UM2 nozzle cone is 3.5 mm tall";
  EXPECT_NEAR(plain->aabb_local.max_.x(), 3.8, 0.01) << "and 3.8 mm in radius at the top";
  const auto doubled = to_fcl_geometry(nozzle_mesh_shape(Vec3(1.0, 1.0, 2.0)));
  EXPECT_NEAR(doubled->aabb_local.max_.z(), 7.0, 2e-4);
  EXPECT_NEAR(doubled->aabb_local.max_.x(), 3.8, 0.01);
}

TEST(FclGeometry, CylinderIsCentredOnItsOriginAlongZLikeUrdf) {
  CollisionShape cylinder;
  cylinder.type = CollisionShape::Type::Cylinder;
  cylinder.radius_mm = 1.0;
  cylinder.length_mm = 10.0;
  const fcl::CollisionObjectd rod(to_fcl_geometry(cylinder), fcl::Transform3d::Identity());
  const auto touches = [&rod](const Vec3& min, const Vec3& max) {
    const fcl::CollisionObjectd block = material_block(min, max);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    return fcl::collide(&rod, &block, request, result) > 0;
  };
  EXPECT_TRUE(touches({-0.5, -0.5, 4.0}, {0.5, 0.5, 4.9})) << "the top half is at +z";
  EXPECT_TRUE(touches({-0.5, -0.5, -4.9}, {0.5, 0.5, -4.0})) << "the bottom half is at -z";
  EXPECT_FALSE(touches({-0.5, -0.5, 5.1}, {0.5, 0.5, 6.0})) << "the rod ends at length / 2";
}

TEST(FclGeometry, MissingMeshFileIsAnInputErrorNamingIt) {
  CollisionShape shape = nozzle_mesh_shape();
  shape.mesh_path = "/nonexistent/nozzle.stl";
  try {
    to_fcl_geometry(shape);
    ADD_FAILURE() << "expected an InputError for a missing mesh";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/nozzle.stl"), std::string::npos) << error.what();
  }
}

TEST(FclGeometry, MaterialUnderTheUltimaker2FanShroudCollidesWithItAndTheMirrorImageDoesNot) {
  const PrinterModel printer = load_printer("ultimaker2");
  const Vec3 tip(100.0, 50.0, 10.0);
  // 16 mm tall: above the shroud's bottom (tip + 4 mm), below the head body (tip + 7.5 mm).
  const auto plus_x = links_touching(printer, tip, material_block({112.0, 47.0, 0.0}, {118.0, 53.0, 16.0}));
  EXPECT_EQ(plus_x, std::set<std::string>{"fan_shroud"}) << "touching: " << joined(plus_x);
  const auto minus_x = links_touching(printer, tip, material_block({82.0, 47.0, 0.0}, {88.0, 53.0, 16.0}));
  EXPECT_TRUE(minus_x.empty()) << "the -X side has no shroud, but touching: " << joined(minus_x);
}

TEST(FclGeometry, Ultimaker2NozzleConeClearsMaterialBelowItsFortyFiveDegreeFlank) {
  const PrinterModel printer = load_printer("ultimaker2");
  const Vec3 tip(100.0, 50.0, 10.0);
  // At 0.5 mm beside the axis the 45-degree cone (0.3 mm at the tip) passes 0.2 mm above the tip.
  const auto low = links_touching(printer, tip, material_block({100.5, 49.0, 0.0}, {102.0, 51.0, 10.1}));
  EXPECT_TRUE(low.empty()) << "touching: " << joined(low);
  const auto high = links_touching(printer, tip, material_block({100.5, 49.0, 0.0}, {102.0, 51.0, 10.4}));
  EXPECT_EQ(high, std::set<std::string>{"nozzle"}) << "touching: " << joined(high);
}

TEST(FclGeometry, E3dFanDuctRingCollidesAroundTheNozzleButLeavesItsMiddleFree) {
  const PrinterModel printer = load_printer("e3d_slim");
  const Vec3 tip(100.0, 50.0, 10.0);
  // The ring spans 15..22 mm from the axis, 10..16 mm above the tip; -X avoids the carriage.
  const auto ring = links_touching(printer, tip, material_block({80.0, 48.0, 0.0}, {82.0, 52.0, 21.0}));
  EXPECT_EQ(ring, std::set<std::string>{"fan_duct"}) << "touching: " << joined(ring);
  const auto gap = links_touching(printer, tip, material_block({85.5, 48.0, 0.0}, {86.5, 52.0, 30.0}));
  EXPECT_TRUE(gap.empty()) << "between heat sink and duct, touching: " << joined(gap);
}

}  // namespace
}  // namespace nps
