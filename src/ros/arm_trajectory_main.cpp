// arm_trajectory: the arm cell bridge node (toolpath -> arm and extruder JointTrajectory commands).
#include <ros/ros.h>

#include "nonplanar_slicer/ros/arm_trajectory_bridge.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "arm_trajectory");
  nonplanar_slicer::ArmTrajectoryBridge bridge{ros::NodeHandle(), ros::NodeHandle("~")};
  ros::spin();
  return 0;
}
