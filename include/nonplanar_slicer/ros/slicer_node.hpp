// The slicer's ROS node: reads its parameters and answers /slice and /slice_action with the core
// pipeline.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/Pose.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "nonplanar_slicer/Slice.h"
#include "nonplanar_slicer/SliceAction.h"
#include "nonplanar_slicer/Toolpath.h"
#include "nonplanar_slicer/common/progress.hpp"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "nonplanar_slicer/ros/gcode_streamer.hpp"
#include "nonplanar_slicer/ros/head_joint_states.hpp"

namespace nonplanar_slicer {

// Resolves the G-code path of a request below 'output_dir': an empty 'requested' gives
// 'output_dir'/'generated_name', a relative one is taken below 'output_dir', an absolute one
// must lie below it. Throws nps::InputError when the path leaves 'output_dir' (also through
// '..' or a symlink).
std::string ResolveGcodePath(const std::string& requested, const std::string& output_dir,
                             const std::string& generated_name);

// Owns the node's handles and serves the /slice service and the /slice_action action (same job,
// plus feedback and cancellation). Jobs are queued one at a time: the service runs on the node's
// single spinner thread, the action's goals on the action server's own thread, and both take
// job_mutex_ for the whole job, so a job waits until the one running (from either side) ends.
// The action server's topics (goal, cancel) are served by a spinner of their own, so a cancel is
// heard even while a service call holds the main thread.
class SlicerNode {
 public:
  // Reads its parameters from 'private_nh' (~profile, ~output_dir, ~return_gcode, ~frame_id,
  // ~printhead_urdf, ~use_robot_description, ~publish_bed_frame, ~head_joint_states,
  // ~head_animation_speed; see launch/slicer.launch), advertises /slice and /slice_action on 'nh'
  // and the latched ~toolpath_markers and ~toolpath, and publishes the static transforms print_bed -> part
  // (identity until a request gives a mesh_pose) and, unless the URDF does it through
  // robot_state_publisher, world -> print_bed.
  SlicerNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~SlicerNode();

  // How a job ended.
  enum class JobOutcome { kSucceeded, kFailed, kCancelled };

 private:
  using SliceActionServer = actionlib::SimpleActionServer<SliceAction>;

  // Answers 'request' in 'response'; bad input gives success=false and the reason, never an
  // exception.
  bool HandleSlice(Slice::Request& request, Slice::Response& response);
  // Runs a /slice_action goal on the action server's thread: feedback while it runs, then
  // succeeded, aborted (bad goal: success=false and the reason) or preempted ("cancelled").
  void ExecuteSliceAction(const SliceGoalConstPtr& goal);
  // The one job both the service and the action run: waits for job_mutex_, numbers the job,
  // slices 'request' into 'response' and never throws. 'progress' (may be empty) is called by the
  // core; when it returns false the job stops, nothing is written and kCancelled is returned
  // with success=false and message "cancelled".
  JobOutcome RunGuardedJob(const Slice::Request& request, const nps::ProgressCallback& progress,
                           Slice::Response& response);
  // Slices 'request' into 'response' (throws for bad input, nps::Cancelled when cancelled).
  void RunJob(const Slice::Request& request, const std::string& job_id,
              const nps::ProgressCallback& progress, Slice::Response& response);
  // Throws nps::InputError unless a printer driver is heard and no stream of ours still runs
  // (stream_to_printer, before slicing).
  void CheckPrinterReady() const;
  // Streams the G-code file 'gcode_path' of job 'job_id' to the driver; returns the stream's id.
  std::string StreamToPrinter(const std::string& job_id, const std::string& gcode_path);
  // Publishes print_bed -> part ('part_pose') and, with ~publish_bed_frame, world -> print_bed
  // (identity).
  void PublishTransforms(const geometry_msgs::Pose& part_pose);
  // The printhead from the robot_description parameter (null unless ~use_robot_description).
  std::shared_ptr<const nps::PrinterModel> RobotDescriptionPrinter() const;
  // Publishes the markers of 'result' on ~toolpath_markers.
  void PublishMarkers(const nps::SliceResult& result);
  // Publishes the toolpath of job 'job_id' (its G-code 'gcode_text', read as 'parsed') latched on
  // ~toolpath, and moves it into 'copy' unless that is null.
  void PublishToolpath(const nps::ParsedGcode& parsed, const std::string& gcode_text, const std::string& job_id,
                       const nps::PrintConfig& config, Toolpath* copy);

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  std::string package_dir_;  // config/ and urdf/ are below it
  ros::ServiceServer slice_service_;
  ros::Publisher marker_pub_;
  ros::Publisher toolpath_pub_;  // latched ~toolpath: the last job's moves
  tf2_ros::StaticTransformBroadcaster tf_broadcaster_;
  std::string frame_id_;
  std::string default_profile_;
  std::string output_dir_;
  bool return_gcode_ = false;
  std::string printhead_urdf_;        // overrides the profile's printhead_urdf when set
  bool use_robot_description_ = false;
  bool publish_bed_frame_ = true;
  std::unique_ptr<HeadJointStates> head_joint_states_;  // null unless ~head_joint_states
  // stream_to_printer: the G-code goes to printer/gcode in chunks; the streamer's callbacks run
  // on a thread of their own, so a stream goes on while the main thread serves other jobs.
  ros::CallbackQueue stream_queue_;
  std::unique_ptr<ros::AsyncSpinner> stream_spinner_;
  std::unique_ptr<GcodeStreamer> streamer_;
  std::string streaming_job_;  // the job streamer_ carries (guarded by job_mutex_)
  long started_at_s_ = 0;      // wall clock at start, part of the streamed jobs' ids
  unsigned long job_counter_ = 0;  // guarded by job_mutex_
  std::mutex job_mutex_;            // held for the whole of a job (service or action)
  ros::CallbackQueue action_queue_;
  std::unique_ptr<ros::AsyncSpinner> action_spinner_;
  std::unique_ptr<SliceActionServer> action_server_;
};

}  // namespace nonplanar_slicer
