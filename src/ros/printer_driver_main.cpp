// printer_driver_node: prints G-code streamed on /printer/gcode on a Marlin printer's serial port.
#include <ros/ros.h>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/ros/printer_driver_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "printer_driver_node");
  nonplanar_slicer::PrinterDriverOptions options;
  try {
    options = nonplanar_slicer::ReadPrinterDriverOptions(ros::NodeHandle("~"));
  } catch (const nps::InputError& e) {
    ROS_FATAL("printer_driver_node: %s", e.what());
    return 2;
  }
  nonplanar_slicer::PrinterDriverNode node(ros::NodeHandle(), options);
  // One callback thread; the node's serial thread does the printer's I/O.
  ros::spin();
  return 0;
}
