// slicer_node: the /slice service of the nonplanar slicer.
#include <ros/ros.h>

#include "nonplanar_slicer/ros/slicer_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "slicer_node");
  nonplanar_slicer::SlicerNode node(ros::NodeHandle(), ros::NodeHandle("~"));
  // One thread: requests are served one at a time.
  ros::spin();
  return 0;
}
