// The slicer's printhead for the arm cell (urdf/ur5e_extruder_head.urdf) holds the arm's tool
// at every turn the IK may give it: the fixed underside the slicer checks is conservative.
#include <gtest/gtest.h>

#include <cmath>

#include "nonplanar_slicer/arm/arm_trajectory.hpp"
#include "nonplanar_slicer/collision/printer_model.hpp"

namespace nps {
namespace {

const std::string kDir = std::string(NPS_SOURCE_DIR);

// Points of a shape's surface in its link frame (mm): box corners, cylinder rims.
std::vector<Vec3> SurfacePoints(const CollisionShape& shape) {
  std::vector<Vec3> points;
  if (shape.type == CollisionShape::Type::Box) {
    const Vec3 h = 0.5 * shape.box_size_mm;
    for (int i = 0; i < 8; ++i) points.push_back(Vec3(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z()));
  } else if (shape.type == CollisionShape::Type::Cylinder) {
    for (int i = 0; i < 72; ++i) {
      const double a = i * M_PI / 36.0;
      for (double z : {-0.5 * shape.length_mm, 0.5 * shape.length_mm}) {
        points.push_back(Vec3(shape.radius_mm * std::cos(a), shape.radius_mm * std::sin(a), z));
      }
    }
  }
  for (Vec3& p : points) p = shape.origin * p;
  return points;
}

// Whether 'p' (tip frame, mm) lies in one of the head's vertical cylinders (placed with the tip at 0).
bool InsideHead(const Vec3& p, const PrinterModel& head) {
  const std::vector<Eigen::Isometry3d> poses = head.link_poses(Vec3::Zero());
  for (std::size_t l = 0; l < head.links().size(); ++l) {
    for (const CollisionShape& s : head.links()[l].shapes) {
      if (s.type != CollisionShape::Type::Cylinder) continue;
      const Vec3 local = (poses[l] * s.origin).inverse() * p;
      if (local.head<2>().norm() <= s.radius_mm + 1e-6 && std::abs(local.z()) <= 0.5 * s.length_mm + 1e-6) return true;
    }
  }
  return false;
}

TEST(ToolSweep, TheSlicersHeadHoldsTheArmsToolAtEveryTurn) {
  const ArmModel arm = ArmModel::from_file(kDir + "/urdf/ur5e_extruder.urdf", "base_link", "nozzle_tip");
  const PrinterModel head = PrinterModel::from_urdf_file(kDir + "/urdf/ur5e_extruder_head.urdf", kDir);
  ArmCellOptions options;
  std::size_t checked = 0;
  for (int k = 0; k < 72; ++k) {  // the tool turned 5 deg apart, the tip over the bed's middle
    const double turn = k * M_PI / 36.0;
    const Eigen::Isometry3d goal = options.bed_pose * Eigen::Translation3d(0.1, 0.1, 0.01) *
                                   Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ());
    Eigen::VectorXd q;
    ASSERT_TRUE(arm.solve(goal, options.home, &q)) << "turn " << k * 5 << " deg";
    const std::vector<Eigen::Isometry3d> poses = arm.link_poses(q);
    const Eigen::Isometry3d tip_from_base = arm.tip_pose(q).inverse();
    for (std::size_t l = 0; l < arm.chain_links().size(); ++l) {
      const std::string& link = arm.chain_links()[l];
      if (link != "extruder" && link != "hotend") continue;  // the tool below the flange
      Eigen::Isometry3d in_tip = tip_from_base * poses[l];
      in_tip.translation() *= 1e3;
      for (const CollisionShape& shape : arm.link_shapes()[l]) {
        for (const Vec3& p : SurfacePoints(shape)) {
          ASSERT_TRUE(InsideHead(in_tip * p, head)) << link << " at turn " << k * 5 << " deg: point "
                                                    << (in_tip * p).transpose() << " mm outside the head";
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 1000u);
}

}  // namespace
}  // namespace nps
