// printer_driver_node: prints G-code streamed on /printer/gcode on a Marlin printer's serial port.
#include <ros/ros.h>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/ros/printer_driver_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "printer_driver_node");
  // A handle that lives as long as main: when the last handle goes, roscpp shuts down (and its
  // console with it), so a temporary one here would silence every later ROS_INFO and ROS_ERROR.
  ros::NodeHandle private_nh("~");
  nonplanar_slicer::PrinterDriverOptions options;
  try {
    options = nonplanar_slicer::ReadPrinterDriverOptions(private_nh);
  } catch (const nps::InputError& e) {
    ROS_FATAL("printer_driver_node: %s", e.what());
    return 2;
  }
  nonplanar_slicer::PrinterDriverNode node(ros::NodeHandle(), options);
  // One callback thread; the node's serial thread does the printer's I/O.
  ros::spin();
  return 0;
}
