// The example cell bridge: turns a nonplanar_slicer/Toolpath into a trajectory_msgs/JointTrajectory
// of the URDF printer's joints, the form a cell's joint controller executes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <trajectory_msgs/JointTrajectory.h>

#include "nonplanar_slicer/Toolpath.h"
#include "nonplanar_slicer/collision/printer_model.hpp"

namespace nonplanar_slicer {

// Returns the trajectory of 'joints' (names of prismatic joints of 'printer', metres) that moves
// the tool tip along 'toolpath': a first point at toolpath.start at time 0, then one point per
// segment that takes time, reached after length / feed_rate (straight, at the G-code's feed rate;
// no acceleration). Retracts and unretracts keep the joints where they are for
// |extrusion| / feed_rate, so the timing stays the G-code's. Throws nps::InputError for a
// segment with no feed rate, a SET_POSITION segment after the first move (the machine would jump)
// and a joint 'printer' does not have.
trajectory_msgs::JointTrajectory ToJointTrajectory(const Toolpath& toolpath, const nps::PrinterModel& printer,
                                                   const std::vector<std::string>& joints);

// Subscribes to 'toolpath' and publishes each one's trajectory latched on 'joint_trajectory'.
// The printer is the URDF in the parameter 'robot_description'; ~joints (default [x, y, z])
// names the joints to drive.
class ToolpathToTrajectory {
 public:
  ToolpathToTrajectory(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  void HandleToolpath(const Toolpath::ConstPtr& toolpath);

  ros::NodeHandle nh_;
  ros::Subscriber subscriber_;
  ros::Publisher publisher_;
  std::vector<std::string> joints_;
  std::shared_ptr<const nps::PrinterModel> printer_;  // null until robot_description reads
};

}  // namespace nonplanar_slicer
