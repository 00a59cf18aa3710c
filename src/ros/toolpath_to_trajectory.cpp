// The example cell bridge: a nonplanar_slicer/Toolpath to a JointTrajectory of the printer's joints.
#include "nonplanar_slicer/ros/toolpath_to_trajectory.hpp"

#include <cmath>
#include <map>
#include <utility>

#include <ros/package.h>

#include "nonplanar_slicer/common/error.hpp"

namespace nonplanar_slicer {
namespace {

nps::Vec3 ToMillimetres(const geometry_msgs::Point& p) { return nps::Vec3(p.x, p.y, p.z) * 1e3; }

// The point of 'joints' with the tip at 'tip_mm', reached at 'time_s'.
trajectory_msgs::JointTrajectoryPoint PointAt(const nps::PrinterModel& printer, const std::vector<std::string>& joints,
                                              const nps::Vec3& tip_mm, double time_s) {
  const std::map<std::string, double> values = printer.joint_values(tip_mm);
  trajectory_msgs::JointTrajectoryPoint point;
  for (const std::string& joint : joints) {
    const auto value = values.find(joint);
    if (value == values.end()) {
      throw nps::InputError("~joints names '" + joint + "', which is no prismatic joint of the printer '" +
                            printer.name() + "'; name the joints that move its tool tip");
    }
    point.positions.push_back(value->second * 1e-3);  // URDF prismatic joints are in metres
  }
  point.time_from_start = ros::Duration(time_s);
  return point;
}

}  // namespace

trajectory_msgs::JointTrajectory ToJointTrajectory(const Toolpath& toolpath, const nps::PrinterModel& printer,
                                                   const std::vector<std::string>& joints) {
  trajectory_msgs::JointTrajectory trajectory;
  trajectory.header.frame_id = toolpath.header.frame_id;  // stamp 0: start when received
  trajectory.joint_names = joints;
  nps::Vec3 tip = ToMillimetres(toolpath.start);
  double time_s = 0.0;
  trajectory.points.push_back(PointAt(printer, joints, tip, time_s));
  bool moved = false;
  for (const ToolpathSegment& segment : toolpath.segments) {
    const nps::Vec3 end = ToMillimetres(segment.end.position);
    if (segment.kind == ToolpathSegment::SET_POSITION) {
      if (moved && end != tip) {
        throw nps::InputError("toolpath: G-code line " + std::to_string(segment.gcode_line) +
                              " sets the position (G28/G92) in the middle of the job; a joint trajectory "
                              "cannot jump, so slice without it in the profile's G-code");
      }
      tip = end;
      trajectory.points.front() = PointAt(printer, joints, tip, 0.0);
      continue;
    }
    const double length_m = segment.kind == ToolpathSegment::EXTRUDE || segment.kind == ToolpathSegment::TRAVEL
                                ? (end - tip).norm() * 1e-3
                                : std::abs(segment.extrusion);
    if (length_m <= 0.0) continue;  // takes no time: no point of its own
    if (!(segment.feed_rate > 0.0)) {
      throw nps::InputError("toolpath: the segment of G-code line " + std::to_string(segment.gcode_line) +
                            " has no feed rate; every move needs one to be timed");
    }
    time_s += length_m / segment.feed_rate;
    tip = end;
    moved = true;
    trajectory.points.push_back(PointAt(printer, joints, tip, time_s));
  }
  return trajectory;
}

ToolpathToTrajectory::ToolpathToTrajectory(ros::NodeHandle nh, ros::NodeHandle private_nh) : nh_(std::move(nh)) {
  private_nh.param<std::vector<std::string>>("joints", joints_, {"x", "y", "z"});
  std::string urdf;
  if (!nh_.getParam("robot_description", urdf) || urdf.empty()) {
    ROS_ERROR("toolpath_to_trajectory: the parameter '%s' holds no URDF; load the printer's (as "
              "slicer.launch does) and start again", nh_.resolveName("robot_description").c_str());
  } else {
    const std::string package_dir = ros::package::getPath("nonplanar_slicer");
    try {
      printer_ = std::make_shared<nps::PrinterModel>(
          nps::PrinterModel::from_urdf_string(urdf, "robot_description", package_dir, package_dir));
    } catch (const std::exception& e) {
      ROS_ERROR("toolpath_to_trajectory: robot_description: %s", e.what());
    }
  }
  publisher_ = nh_.advertise<trajectory_msgs::JointTrajectory>("joint_trajectory", 1, true);
  subscriber_ = nh_.subscribe("toolpath", 1, &ToolpathToTrajectory::HandleToolpath, this);
  ROS_INFO("toolpath_to_trajectory: %s -> %s", subscriber_.getTopic().c_str(), publisher_.getTopic().c_str());
}

void ToolpathToTrajectory::HandleToolpath(const Toolpath::ConstPtr& toolpath) {
  if (!printer_) {
    ROS_ERROR("toolpath_to_trajectory: no printer (robot_description); toolpath of %s dropped",
              toolpath->job_id.c_str());
    return;
  }
  try {
    trajectory_msgs::JointTrajectory trajectory = ToJointTrajectory(*toolpath, *printer_, joints_);
    ROS_INFO("toolpath_to_trajectory: %s: %zu points over %.1f s", toolpath->job_id.c_str(),
             trajectory.points.size(), trajectory.points.back().time_from_start.toSec());
    publisher_.publish(trajectory);
  } catch (const std::exception& e) {
    ROS_ERROR("toolpath_to_trajectory: %s: %s", toolpath->job_id.c_str(), e.what());
  }
}

}  // namespace nonplanar_slicer
