// The arm's links against what it printed before: a tall tower in the forearm's way refuses the
// job naming the forearm, judged by the test's own DH geometry of the forearm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "arm/ur5e_dh.hpp"
#include "nonplanar_slicer/arm/arm_collision.hpp"
#include "nonplanar_slicer/common/error.hpp"

namespace nps {
namespace {

const std::string kArmUrdf = std::string(NPS_SOURCE_DIR) + "/urdf/ur5e_extruder.urdf";
// The tower: a 20 x 20 mm wall, 1 mm layers up to 320 mm, at x 95..115, y -15..5 of the bed.
constexpr double kTowerLo[3] = {95.0, -15.0, 0.0};
constexpr double kTowerHi[3] = {115.0, 5.0, 320.0};
constexpr double kForearmRadiusMm = 40.0;  // the URDF's forearm cylinder
constexpr int kDescentLine = 3 + 320 * 6 + 3;

// The G-code: the tower (when 'with_tower'), then a lift, a travel out to (250, 100) and the
// descent (line kDescentLine) to print there, under the forearm's sweep through the tower.
std::string TowerJob(bool with_tower) {
  std::ostringstream g;
  g << "G90\nM83\nG1 X95 Y-15 Z1 F3000\n";
  for (int layer = 1; layer <= 320; ++layer) {
    g << ";LAYER_CHANGE\n";
    if (with_tower) {
      g << "G1 X95 Y-15 Z" << layer << " F3000\nG1 X115 Y-15 E0.8 F1800\nG1 X115 Y5 E0.8\nG1 X95 Y5 E0.8\n"
        << "G1 X95 Y-15 E0.8\n";
    } else {
      g << "G1 X95 Y-15 Z" << layer << " F3000\n;\n;\n;\n;\n";
    }
  }
  g << "G1 Z340 F3000\nG1 X250 Y100\nG1 Z0.3\nG1 X260 Y100 E0.5 F1200\n";
  return g.str();
}

ArmCellOptions CellOptions() {
  ArmCellOptions options;
  options.bed_pose = Eigen::Isometry3d(Eigen::Translation3d(0.3, -0.1, 0.0));
  return options;
}

ArmCollisionOptions CollisionOptions() {
  ArmCollisionOptions options;
  options.bead_height_mm = 1.0;  // the tower's layers
  return options;
}

double DistanceToTower(const Eigen::Vector3d& p) {
  double squared = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double d = std::max({kTowerLo[i] - p(i), 0.0, p(i) - kTowerHi[i]});
    squared += d * d;
  }
  return std::sqrt(squared);
}

// The forearm as UR's DH table has it: from the elbow (frame 2) to the wrist (frame 3), bed mm.
double ForearmDistanceToTower(const Eigen::VectorXd& q) {
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  Eigen::Vector3d elbow, wrist;
  for (int i = 0; i < 3; ++i) {
    frame = frame * Eigen::AngleAxisd(q(i), Eigen::Vector3d::UnitZ()) *
            Eigen::Translation3d(testing::kUr5eA[i], 0.0, testing::kUr5eD[i]) *
            Eigen::AngleAxisd(testing::kUr5eAlpha[i], Eigen::Vector3d::UnitX());
    if (i == 1) elbow = frame.translation();
  }
  wrist = frame.translation();
  const Eigen::Isometry3d bed_from_base = CellOptions().bed_pose.inverse();
  double nearest = 1e9;
  for (int s = 0; s <= 400; ++s) {
    const Eigen::Vector3d p = bed_from_base * (elbow + (wrist - elbow) * (s / 400.0));
    nearest = std::min(nearest, DistanceToTower(p * 1e3));
  }
  return nearest;
}

TEST(ArmCollision, ForearmSweepingThroughATowerPrintedBeforeIsRefusedNamingIt) {
  const ArmModel arm = ArmModel::from_file(kArmUrdf, "base_link", "nozzle_tip");
  const ParsedGcode gcode = read_gcode_text(TowerJob(true));
  const ArmTrajectory trajectory = plan_arm_path(gcode, arm, CellOptions());
  const auto hit = find_arm_collision(gcode, trajectory, arm, CellOptions(), CollisionOptions());
  ASSERT_TRUE(hit.has_value()) << "the arm came down through a 320 mm tower unrefused";
  EXPECT_EQ(hit->link, "forearm_link");
  EXPECT_EQ(hit->gcode_line, kDescentLine);
  // The test's own geometry agrees: the forearm's axis is within its radius of the tower there,
  // and was clear of it at the point before.
  EXPECT_LE(ForearmDistanceToTower(trajectory.samples[hit->sample].q), kForearmRadiusMm + 1.0);
  EXPECT_GT(ForearmDistanceToTower(trajectory.samples[hit->sample - 1].q), kForearmRadiusMm - 1.0);
  try {
    refuse_arm_collisions(gcode, trajectory, arm, CellOptions(), CollisionOptions());
    FAIL() << "refuse_arm_collisions let the job pass";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'forearm_link'"), std::string::npos) << message;
    EXPECT_NE(message.find("G-code line " + std::to_string(kDescentLine)), std::string::npos) << message;
    EXPECT_NE(message.find("point (250.000, 100.000,"), std::string::npos) << message;
  }
}

// Without the tower the same moves pass: the refusal above is the tower's.
TEST(ArmCollision, SameMovesWithoutTheTowerPass) {
  const ArmModel arm = ArmModel::from_file(kArmUrdf, "base_link", "nozzle_tip");
  const ParsedGcode gcode = read_gcode_text(TowerJob(false));
  const ArmTrajectory trajectory = plan_arm_path(gcode, arm, CellOptions());
  EXPECT_FALSE(find_arm_collision(gcode, trajectory, arm, CellOptions(), CollisionOptions()).has_value());
}

}  // namespace
}  // namespace nps
