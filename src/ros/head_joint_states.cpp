// Joint states of the URDF printer: the head parked, or moving along the last job's G-code.
#include "nonplanar_slicer/ros/head_joint_states.hpp"

#include <algorithm>
#include <utility>

#include <sensor_msgs/JointState.h>

namespace nonplanar_slicer {
namespace {
// The head rises this far above the last point when a job's playback ends.
constexpr double kParkLiftMm = 10.0;
// G-code moves without a feed rate (there should be none) play at this speed.
constexpr double kFallbackFeedrateMmS = 50.0;
}  // namespace

HeadJointStates::HeadJointStates(ros::NodeHandle nh, std::shared_ptr<const nps::PrinterModel> printer,
                                 double speed_factor, double rate_hz, const nps::Vec3& park_mm)
    : nh_(std::move(nh)), speed_factor_(speed_factor), park_mm_(park_mm), printer_(std::move(printer)) {
  nh_.setCallbackQueue(&queue_);
  publisher_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / std::max(1.0, rate_hz)), &HeadJointStates::Publish, this);
  spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
  spinner_->start();
}

HeadJointStates::~HeadJointStates() {
  spinner_->stop();
  timer_.stop();
}

void HeadJointStates::SetPrinter(std::shared_ptr<const nps::PrinterModel> printer) {
  std::lock_guard<std::mutex> lock(mutex_);
  printer_ = std::move(printer);
}

void HeadJointStates::Play(const std::vector<nps::GcodeMove>& moves) {
  std::vector<Waypoint> waypoints;
  if (speed_factor_ > 0.0) {
    double t = 0.0;
    for (const nps::GcodeMove& m : moves) {
      if (!m.is_extrusion && !m.is_travel) continue;  // retracts and unretracts move no axis
      if (waypoints.empty()) waypoints.push_back({0.0, m.from});
      const double feedrate = m.feedrate_mm_s > 0.0 ? m.feedrate_mm_s : kFallbackFeedrateMmS;
      t += m.length_mm() / (feedrate * speed_factor_);
      waypoints.push_back({t, m.to});
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!moves.empty()) park_mm_ = moves.back().to + nps::Vec3(0.0, 0.0, kParkLiftMm);
  waypoints_ = std::move(waypoints);
  started_ = ros::WallTime::now();
}

nps::Vec3 HeadJointStates::TipAt(double time_s) const {
  if (waypoints_.empty() || time_s >= waypoints_.back().time_s) return park_mm_;
  const auto after = std::upper_bound(waypoints_.begin(), waypoints_.end(), time_s,
                                      [](double t, const Waypoint& w) { return t < w.time_s; });
  if (after == waypoints_.begin()) return after->tip_mm;
  const Waypoint& a = *(after - 1);
  const Waypoint& b = *after;
  const double span = b.time_s - a.time_s;
  const double f = span > 0.0 ? (time_s - a.time_s) / span : 1.0;
  return a.tip_mm + (b.tip_mm - a.tip_mm) * f;
}

void HeadJointStates::Publish(const ros::WallTimerEvent&) {
  sensor_msgs::JointState msg;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!printer_) return;
    const nps::Vec3 tip = TipAt((ros::WallTime::now() - started_).toSec());
    if (!waypoints_.empty() && (ros::WallTime::now() - started_).toSec() >= waypoints_.back().time_s)
      waypoints_.clear();  // playback over: parked from now on
    try {
      for (const auto& [name, value_mm] : printer_->joint_values(tip)) {
        msg.name.push_back(name);
        msg.position.push_back(value_mm * 1e-3);  // URDF prismatic joints are in metres
      }
    } catch (const std::exception& e) {
      if (last_error_ != e.what()) ROS_WARN("head joint states: %s", e.what());
      last_error_ = e.what();
      return;
    }
  }
  msg.header.stamp = ros::Time::now();
  publisher_.publish(msg);
}

}  // namespace nonplanar_slicer
