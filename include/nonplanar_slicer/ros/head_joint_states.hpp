// Joint states of the URDF printer for robot_state_publisher: the head parked, or moving along
// the last job's G-code so rviz shows it printing.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "nonplanar_slicer/collision/printer_model.hpp"
#include "nonplanar_slicer/gcode/gcode_move.hpp"

namespace nonplanar_slicer {

// Publishes sensor_msgs/JointState on 'joint_states' at a fixed rate. The joint values come
// from the printer's URDF (PrinterModel::joint_values), so which joint moves which axis is the
// URDF's business. The timer runs on a thread of its own, so the head keeps moving while a
// job holds the node's main thread; Play() may be called from any thread.
class HeadJointStates {
 public:
  // 'speed_factor': playback speed as a multiple of the G-code's feed rates (0 keeps the head
  // parked); 'park_mm': the nozzle tip's position (print_bed frame, mm) before and after a job.
  HeadJointStates(ros::NodeHandle nh, std::shared_ptr<const nps::PrinterModel> printer, double speed_factor,
                  double rate_hz, const nps::Vec3& park_mm);
  ~HeadJointStates();

  // Replaces the printer (a new job may use another URDF).
  void SetPrinter(std::shared_ptr<const nps::PrinterModel> printer);
  // Moves the head along 'moves' (travels and extrusions, mm), then parks it above the end.
  void Play(const std::vector<nps::GcodeMove>& moves);

 private:
  struct Waypoint {
    double time_s;   // playback time at which the tip is at 'tip_mm'
    nps::Vec3 tip_mm;
  };
  void Publish(const ros::WallTimerEvent& event);
  nps::Vec3 TipAt(double time_s) const;  // needs mutex_

  ros::NodeHandle nh_;
  ros::CallbackQueue queue_;
  ros::Publisher publisher_;
  ros::WallTimer timer_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  double speed_factor_;
  nps::Vec3 park_mm_;
  std::mutex mutex_;  // guards everything below
  std::shared_ptr<const nps::PrinterModel> printer_;
  std::vector<Waypoint> waypoints_;  // empty: parked
  ros::WallTime started_;
  std::string last_error_;
};

}  // namespace nonplanar_slicer
