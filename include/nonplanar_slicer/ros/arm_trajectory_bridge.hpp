// The arm cell bridge: a nonplanar_slicer/Toolpath to the JointTrajectory of a serial arm's
// joints (what ros_control's joint_trajectory_controller takes as its command), and the
// extruder's filament as a JointTrajectory of its own with the same times.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include <ros/ros.h>
#include <trajectory_msgs/JointTrajectory.h>

#include "nonplanar_slicer/Toolpath.h"
#include "nonplanar_slicer/arm/arm_trajectory.hpp"

namespace nonplanar_slicer {

// The moves of 'toolpath' as the core's G-code moves (mm, mm/s; lines kept). Throws
// nps::InputError for a SET_POSITION after the first move (the arm's frame cannot shift).
nps::ParsedGcode ToParsedGcode(const Toolpath& toolpath);

// The arm's trajectory (joint positions in rad and velocities) and the extruder's: one joint
// 'extruder_joint' whose position is the filament pushed since the start, in metres. Both have
// the same points at the same times_from_start and the same header.
std::pair<trajectory_msgs::JointTrajectory, trajectory_msgs::JointTrajectory> ToArmTrajectoryMsgs(
    const nps::ArmTrajectory& trajectory, const std::string& extruder_joint);

// Subscribes to 'toolpath'; plans each (IK, time law, link check) for the arm in the parameter
// 'robot_description' and publishes latched on 'arm_controller/command' and
// 'extruder_controller/command'. Parameters: ~base_link (base_link), ~tip_link (nozzle_tip),
// ~bed_pose ([x, y, z, roll, pitch, yaw] of print_bed in the base, m and rad),
// ~extruder_joint (extruder). A refused job is logged with its reason and nothing is published.
class ArmTrajectoryBridge {
 public:
  ArmTrajectoryBridge(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  void HandleToolpath(const Toolpath::ConstPtr& toolpath);

  ros::NodeHandle nh_;
  ros::Subscriber subscriber_;
  ros::Publisher arm_publisher_, extruder_publisher_;
  nps::ArmCellOptions options_;
  std::string extruder_joint_;
  std::shared_ptr<const nps::ArmModel> arm_;  // null until robot_description reads
};

}  // namespace nonplanar_slicer
