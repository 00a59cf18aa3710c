// The slicer's ROS node: reads its parameters and answers /slice with the core pipeline.
#pragma once

#include <string>

#include <geometry_msgs/Pose.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "nonplanar_slicer/Slice.h"
#include "nonplanar_slicer/pipeline/slicer.hpp"

namespace nonplanar_slicer {

// Resolves the G-code path of a request below 'output_dir': an empty 'requested' gives
// 'output_dir'/'generated_name', a relative one is taken below 'output_dir', an absolute one
// must lie below it. Throws nps::InputError when the path leaves 'output_dir' (also through
// '..' or a symlink).
std::string ResolveGcodePath(const std::string& requested, const std::string& output_dir,
                             const std::string& generated_name);

// Owns the node's handles and serves /slice. Requests are served one at a time, in the order
// they arrive: the node spins a single thread, so a second call waits for the first to finish.
class SlicerNode {
 public:
  // Reads ~profile, ~output_dir, ~return_gcode and ~frame_id from 'private_nh', advertises
  // /slice on 'nh' and the latched ~toolpath_markers, and publishes the static transforms
  // world -> print_bed -> part (identity until a request gives a mesh_pose).
  SlicerNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  // Answers 'request' in 'response'; bad input gives success=false and the reason, never an
  // exception.
  bool HandleSlice(Slice::Request& request, Slice::Response& response);
  // Slices 'request' into 'response' (throws for bad input).
  void RunJob(const Slice::Request& request, const std::string& job_id, Slice::Response& response);
  // Publishes world -> print_bed (identity) and print_bed -> part ('part_pose').
  void PublishTransforms(const geometry_msgs::Pose& part_pose);
  // Publishes the markers of 'result' on ~toolpath_markers.
  void PublishMarkers(const nps::SliceResult& result);

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  ros::ServiceServer slice_service_;
  ros::Publisher marker_pub_;
  tf2_ros::StaticTransformBroadcaster tf_broadcaster_;
  std::string frame_id_;
  std::string default_profile_;
  std::string output_dir_;
  bool return_gcode_ = false;
  unsigned long job_counter_ = 0;
};

}  // namespace nonplanar_slicer
