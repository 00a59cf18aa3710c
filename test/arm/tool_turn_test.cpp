// The tool's free turn about its own axis: a path that passes 0.1 m beside the arm's base axis
// (near the shoulder singularity) is planned by turning the tool, and refused without the turn.
#include <gtest/gtest.h>

#include <cmath>

#include "arm/ur5e_dh.hpp"
#include "nonplanar_slicer/arm/arm_trajectory.hpp"
#include "nonplanar_slicer/common/error.hpp"

namespace nps {
namespace {

const std::string kArmUrdf = std::string(NPS_SOURCE_DIR) + "/urdf/ur5e_extruder.urdf";

ArmCellOptions NearTheBaseAxis() {
  ArmCellOptions options;
  options.bed_pose = Eigen::Isometry3d(Eigen::Translation3d(-0.1, -0.3, 0.2));
  return options;
}

// Line 4 runs from (0.25, 0.1) to (-0.1, 0.1) m in the base frame, 0.25 m up: 0.1 m beside the
// base's axis.
ParsedGcode PathBesideTheBaseAxis() {
  return read_gcode_text("G90\nM83\nG1 X350 Y400 Z50 F3000\nG1 X0 Y400 E1 F1200\n");
}

// Yoshikawa's manipulability from the test's own DH kinematics: a central-difference Jacobian
// of the tip's position (m) and rotation (rad).
double DhManipulability(const Eigen::VectorXd& q) {
  Eigen::Matrix<double, 6, 6> jacobian;
  const double h = 1e-6;
  for (int j = 0; j < 6; ++j) {
    Eigen::VectorXd plus = q, minus = q;
    plus(j) += h;
    minus(j) -= h;
    const Eigen::Isometry3d a = testing::DhTipPose(plus), b = testing::DhTipPose(minus);
    const Eigen::AngleAxisd turn(a.linear() * b.linear().transpose());
    jacobian.block<3, 1>(0, j) = (a.translation() - b.translation()) / (2 * h);
    jacobian.block<3, 1>(3, j) = turn.axis() * turn.angle() / (2 * h);
  }
  return std::sqrt(std::max(0.0, (jacobian * jacobian.transpose()).determinant()));
}

TEST(ToolTurn, CarriesTheArmPastTheShoulderSingularity) {
  const ArmModel arm = ArmModel::from_file(kArmUrdf, "base_link", "nozzle_tip");
  const ArmCellOptions options = NearTheBaseAxis();
  const ArmTrajectory trajectory = plan_arm_path(PathBesideTheBaseAxis(), arm, options);
  double lowest = 1e9, least_turn = 1e9, most_turn = -1e9;
  for (std::size_t k = 1; k < trajectory.samples.size(); ++k) {
    const ArmSample& s = trajectory.samples[k];
    const Eigen::Isometry3d tip = options.bed_pose.inverse() * testing::DhTipPose(s.q);
    ASSERT_LT((tip.translation() * 1e3 - s.tip_mm).norm(), 0.05) << "point " << k;
    ASSERT_GT(tip.linear()(2, 2), std::cos(0.5 * M_PI / 180.0)) << "the tool tilts at point " << k;
    ASSERT_LE((s.q - trajectory.samples[k - 1].q).cwiseAbs().maxCoeff(), options.max_joint_step_rad) << k;
    lowest = std::min(lowest, DhManipulability(s.q));
    least_turn = std::min(least_turn, s.tool_turn_rad);
    most_turn = std::max(most_turn, s.tool_turn_rad);
  }
  EXPECT_GE(lowest, options.min_manipulability * 0.99) << "the margin the IK states";
  EXPECT_GT(most_turn - least_turn, 0.5) << "the tool should have turned to get by";
}

TEST(ToolTurn, WithoutTheTurnTheSamePathIsRefused) {
  const ArmModel arm = ArmModel::from_file(kArmUrdf, "base_link", "nozzle_tip");
  ArmCellOptions options = NearTheBaseAxis();
  options.tool_turn_step_deg = 0.0;
  EXPECT_THROW(plan_arm_path(PathBesideTheBaseAxis(), arm, options), InputError);
}

}  // namespace
}  // namespace nps
