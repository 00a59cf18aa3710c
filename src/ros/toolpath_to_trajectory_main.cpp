// toolpath_to_trajectory: the slicer's toolpaths as joint trajectories of the URDF printer.
#include <ros/ros.h>

#include "nonplanar_slicer/ros/toolpath_to_trajectory.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "toolpath_to_trajectory");
  nonplanar_slicer::ToolpathToTrajectory node(ros::NodeHandle(), ros::NodeHandle("~"));
  ros::spin();
  return 0;
}
