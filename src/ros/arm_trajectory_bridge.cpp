// The arm cell bridge: Toolpath -> the arm's IK and time law -> JointTrajectory commands.
#include "nonplanar_slicer/ros/arm_trajectory_bridge.hpp"

#include <vector>

#include "nonplanar_slicer/arm/arm_collision.hpp"
#include "nonplanar_slicer/common/error.hpp"

namespace nonplanar_slicer {
namespace {

nps::Vec3 ToMillimetres(const geometry_msgs::Point& p) { return nps::Vec3(p.x, p.y, p.z) * 1e3; }

}  // namespace

nps::ParsedGcode ToParsedGcode(const Toolpath& toolpath) {
  nps::ParsedGcode parsed;
  nps::Vec3 at = ToMillimetres(toolpath.start);
  double filament_mm = 0.0;
  for (const ToolpathSegment& segment : toolpath.segments) {
    const nps::Vec3 end = ToMillimetres(segment.end.position);
    if (segment.kind == ToolpathSegment::SET_POSITION) {
      if (!parsed.moves.empty() && (end - at).norm() > 1e-9) {
        throw nps::InputError("toolpath: G-code line " + std::to_string(segment.gcode_line) +
                              " sets the position (G28/G92) in the middle of the job; the arm cannot jump, so "
                              "slice without it in the profile's G-code");
      }
      at = end;
      continue;
    }
    nps::GcodeMove move;
    move.from = at;
    const bool moves = segment.kind == ToolpathSegment::EXTRUDE || segment.kind == ToolpathSegment::TRAVEL;
    move.to = moves ? end : at;
    move.e_from = filament_mm;
    move.e_to = filament_mm + segment.extrusion * 1e3;
    move.feedrate_mm_s = segment.feed_rate * 1e3;
    move.width_mm = segment.width * 1e3;
    move.layer = segment.layer;
    move.line = static_cast<int>(segment.gcode_line);
    move.classify(moves && (move.to - move.from).norm() > 0.0);
    parsed.moves.push_back(move);
    at = move.to;
    filament_mm = move.e_to;
  }
  parsed.end_position = at;
  return parsed;
}

std::pair<trajectory_msgs::JointTrajectory, trajectory_msgs::JointTrajectory> ToArmTrajectoryMsgs(
    const nps::ArmTrajectory& trajectory, const std::string& extruder_joint) {
  trajectory_msgs::JointTrajectory arm, extruder;
  arm.joint_names = trajectory.joint_names;  // stamp 0: start when received
  extruder.joint_names = {extruder_joint};
  const std::vector<Eigen::VectorXd> velocities = nps::sample_velocities(trajectory);
  arm.points.reserve(trajectory.samples.size());
  extruder.points.reserve(trajectory.samples.size());
  for (std::size_t k = 0; k < trajectory.samples.size(); ++k) {
    const nps::ArmSample& sample = trajectory.samples[k];
    trajectory_msgs::JointTrajectoryPoint point;
    point.positions.assign(sample.q.data(), sample.q.data() + sample.q.size());
    point.velocities.assign(velocities[k].data(), velocities[k].data() + velocities[k].size());
    point.time_from_start = ros::Duration(sample.time_s);
    arm.points.push_back(point);
    trajectory_msgs::JointTrajectoryPoint filament;
    filament.positions = {sample.filament_mm * 1e-3};
    filament.time_from_start = point.time_from_start;
    extruder.points.push_back(filament);
  }
  return {arm, extruder};
}

ArmTrajectoryBridge::ArmTrajectoryBridge(ros::NodeHandle nh, ros::NodeHandle private_nh) : nh_(std::move(nh)) {
  std::string base_link, tip_link, urdf;
  private_nh.param<std::string>("base_link", base_link, "base_link");
  private_nh.param<std::string>("tip_link", tip_link, "nozzle_tip");
  private_nh.param<std::string>("extruder_joint", extruder_joint_, "extruder");
  std::vector<double> bed_pose;
  private_nh.param<std::vector<double>>("bed_pose", bed_pose, {0.3, -0.1, 0.0, 0.0, 0.0, 0.0});
  if (bed_pose.size() != 6) {
    ROS_ERROR("arm_trajectory: ~bed_pose has %zu numbers; it takes six: x y z (m) roll pitch yaw (rad)",
              bed_pose.size());
  } else {
    options_.bed_pose = nps::bed_pose_from_xyz_rpy(bed_pose.data());
  }
  if (!nh_.getParam("robot_description", urdf) || urdf.empty()) {
    ROS_ERROR("arm_trajectory: the parameter '%s' holds no URDF; load the arm's and start again",
              nh_.resolveName("robot_description").c_str());
  } else {
    try {
      arm_ = std::make_shared<nps::ArmModel>(urdf, "robot_description", base_link, tip_link);
    } catch (const std::exception& e) {
      ROS_ERROR("arm_trajectory: %s", e.what());
    }
  }
  arm_publisher_ = nh_.advertise<trajectory_msgs::JointTrajectory>("arm_controller/command", 1, true);
  extruder_publisher_ = nh_.advertise<trajectory_msgs::JointTrajectory>("extruder_controller/command", 1, true);
  subscriber_ = nh_.subscribe("toolpath", 1, &ArmTrajectoryBridge::HandleToolpath, this);
  ROS_INFO("arm_trajectory: %s -> %s, %s", subscriber_.getTopic().c_str(), arm_publisher_.getTopic().c_str(),
           extruder_publisher_.getTopic().c_str());
}

void ArmTrajectoryBridge::HandleToolpath(const Toolpath::ConstPtr& toolpath) {
  if (!arm_) {
    ROS_ERROR("arm_trajectory: no arm (robot_description); toolpath of %s dropped", toolpath->job_id.c_str());
    return;
  }
  try {
    const nps::ParsedGcode moves = ToParsedGcode(*toolpath);
    nps::ArmTrajectory trajectory = nps::plan_arm_path(moves, *arm_, options_);
    nps::apply_time_law(*arm_, options_, &trajectory);
    nps::refuse_arm_collisions(moves, trajectory, *arm_, options_, nps::ArmCollisionOptions{});
    auto [arm, extruder] = ToArmTrajectoryMsgs(trajectory, extruder_joint_);
    arm.header.frame_id = extruder.header.frame_id = arm_->base_link();
    ROS_INFO("arm_trajectory: %s: %zu points over %.1f s, lowest manipulability %.4f", toolpath->job_id.c_str(),
             arm.points.size(), trajectory.samples.empty() ? 0.0 : trajectory.samples.back().time_s,
             trajectory.lowest_manipulability);
    arm_publisher_.publish(arm);
    extruder_publisher_.publish(extruder);
  } catch (const std::exception& e) {
    ROS_ERROR("arm_trajectory: %s refused: %s", toolpath->job_id.c_str(), e.what());
  }
}

}  // namespace nonplanar_slicer
