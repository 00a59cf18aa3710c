// A serial arm read from URDF into Orocos KDL: its chain from the base to the nozzle tip, the
// joints' limits, forward and inverse kinematics and the manipulability.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "nonplanar_slicer/collision/printer_model.hpp"

namespace nps {

struct ArmJoint {
  std::string name;
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  double max_velocity_rad_s = 0.0;  // the URDF's <limit velocity>
};

// Loads 'urdf' (text; 'source' names it in errors) and takes the chain from 'base_link' to
// 'tip_link'. Every moving joint of the chain must be revolute or prismatic with limits and a
// velocity limit (a continuous joint or one without <limit velocity> is refused): the time law
// and the IK need both. Poses are in metres and radians, in the base frame.
class ArmModel {
 public:
  ArmModel(const std::string& urdf, const std::string& source, const std::string& base_link,
           const std::string& tip_link);
  ~ArmModel();
  ArmModel(ArmModel&&) noexcept;
  ArmModel& operator=(ArmModel&&) noexcept;

  static ArmModel from_file(const std::string& path, const std::string& base_link, const std::string& tip_link);

  const std::string& name() const { return name_; }
  const std::string& base_link() const { return base_link_; }
  const std::string& tip_link() const { return tip_link_; }
  const std::vector<ArmJoint>& joints() const { return joints_; }
  std::size_t dof() const { return joints_.size(); }
  // The names of the chain's links from the base to the tip, the link of each KDL segment.
  const std::vector<std::string>& chain_links() const { return chain_links_; }
  // The collision shapes of each of chain_links() (mm, in the link's frame; boxes, cylinders
  // and spheres).
  const std::vector<std::vector<CollisionShape>>& link_shapes() const { return link_shapes_; }

  // The tip's pose in the base frame for joint values 'q'.
  Eigen::Isometry3d tip_pose(const Eigen::VectorXd& q) const;
  // The pose of every link of chain_links() (index-aligned) in the base frame.
  std::vector<Eigen::Isometry3d> link_poses(const Eigen::VectorXd& q) const;
  // Yoshikawa's manipulability sqrt(det(J J^T)) of the tip's 6 x n Jacobian (m and rad):
  // 0 at a singularity.
  double manipulability(const Eigen::VectorXd& q) const;
  // Solves for joint values that put the tip at 'target', starting from 'seed' (KDL's
  // Levenberg-Marquardt solver). Returns false when it does not converge to within
  // 1e-5 m and 1e-4 rad; 'q' then holds the solver's last guess.
  bool solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, Eigen::VectorXd* q) const;
  // Whether 'q' lies within every joint's limits.
  bool within_limits(const Eigen::VectorXd& q) const;

 private:
  struct Kdl;  // KDL's chain and solvers, kept out of this header
  std::string name_, base_link_, tip_link_;
  std::vector<ArmJoint> joints_;
  std::vector<std::string> chain_links_;
  std::vector<std::vector<CollisionShape>> link_shapes_;
  std::unique_ptr<Kdl> kdl_;
};

}  // namespace nps
