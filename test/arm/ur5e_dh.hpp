// The test's own forward kinematics of the arm cell: UR's published UR5e DH table and the
// extruder's offsets, multiplied out directly (no KDL, no URDF), to judge the planned joints.
#pragma once

#include <cmath>

#include <Eigen/Geometry>

namespace nps::testing {

// UR5e, standard DH (universal-robots.com, "DH parameters for calculations of kinematics and
// dynamics"): d, a, alpha per joint, metres and radians.
constexpr double kUr5eD[6] = {0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996};
constexpr double kUr5eA[6] = {0.0, -0.425, -0.3922, 0.0, 0.0, 0.0};
constexpr double kUr5eAlpha[6] = {M_PI / 2, 0.0, 0.0, M_PI / 2, -M_PI / 2, 0.0};
// The data sheet's limits: 180 deg/s on every joint; +-360 deg, the elbow +-180 deg.
constexpr double kUr5eVelocity = M_PI;
constexpr double kUr5eLimit[6] = {2 * M_PI, 2 * M_PI, M_PI, 2 * M_PI, 2 * M_PI, 2 * M_PI};

// The nozzle tip in the flange frame: 60 mm off the flange axis, 150 mm out, its z axis back up
// the nozzle (urdf/ur5e_extruder.urdf's tool, as its drawing says).
inline Eigen::Isometry3d FlangeToTip() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0.06, 0.0, 0.15);
  t.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return t;
}

// The tip's pose in the arm's base frame for joint angles 'q': prod Rz(q) Tz(d) Tx(a) Rx(alpha).
inline Eigen::Isometry3d DhTipPose(const Eigen::VectorXd& q) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    const double ct = std::cos(q(i)), st = std::sin(q(i));
    const double ca = std::cos(kUr5eAlpha[i]), sa = std::sin(kUr5eAlpha[i]);
    Eigen::Matrix4d m;
    m << ct, -st * ca, st * sa, kUr5eA[i] * ct,
         st, ct * ca, -ct * sa, kUr5eA[i] * st,
         0, sa, ca, kUr5eD[i],
         0, 0, 0, 1;
    pose = pose * Eigen::Isometry3d(m);
  }
  return pose * FlangeToTip();
}

}  // namespace nps::testing
