// The slicer's ROS node: reads its parameters and answers /slice with the core pipeline.
#include "nonplanar_slicer/ros/slicer_node.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <ros/package.h>
#include <visualization_msgs/MarkerArray.h>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "nonplanar_slicer/ros/marker_conversion.hpp"
#include "nonplanar_slicer/ros/msg_conversion.hpp"

namespace nonplanar_slicer {
namespace {

namespace fs = std::filesystem;

// Turns "package://pkg/rel/path" into the file's path; other paths are returned unchanged.
std::string ResolveMeshPath(const std::string& mesh_path) {
  const std::string scheme = "package://";
  if (mesh_path.rfind(scheme, 0) != 0) return mesh_path;
  const std::string rest = mesh_path.substr(scheme.size());
  const auto slash = rest.find('/');
  const std::string package = rest.substr(0, slash);
  const std::string package_dir = ros::package::getPath(package);
  if (package.empty() || package_dir.empty()) {
    throw nps::InputError("mesh_path '" + mesh_path + "': no ROS package named '" + package + "'");
  }
  return slash == std::string::npos ? package_dir : package_dir + rest.substr(slash);
}

// True when 'path' is 'dir' or lies below it (both normalised).
bool IsBelow(const fs::path& path, const fs::path& dir) {
  auto p = path.begin();
  for (auto d = dir.begin(); d != dir.end(); ++d, ++p) {
    if (d->empty()) continue;  // trailing separator
    if (p == path.end() || *p != *d) return false;
  }
  return true;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string ResolveGcodePath(const std::string& requested, const std::string& output_dir,
                             const std::string& generated_name) {
  const fs::path dir = fs::weakly_canonical(fs::absolute(output_dir));
  fs::path wanted = requested.empty() ? fs::path(generated_name) : fs::path(requested);
  if (wanted.is_relative()) wanted = dir / wanted;
  const fs::path resolved = fs::weakly_canonical(wanted.lexically_normal());
  if (!IsBelow(resolved, dir) || resolved == dir || !resolved.has_filename()) {
    throw nps::InputError("gcode_path '" + requested + "' is outside the node's output directory '" +
                          dir.string() + "' (~output_dir); give a file name or a path below it");
  }
  return resolved.string();
}

SlicerNode::SlicerNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(std::move(nh)), private_nh_(std::move(private_nh)) {
  private_nh_.param<std::string>("profile", default_profile_, "ultimaker2");
  private_nh_.param<std::string>("output_dir", output_dir_, "/tmp/nonplanar_slicer");
  private_nh_.param<bool>("return_gcode", return_gcode_, false);
  private_nh_.param<std::string>("frame_id", frame_id_, "print_bed");
  marker_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("toolpath_markers", 1, true);
  geometry_msgs::Pose identity;
  identity.orientation.w = 1.0;
  PublishTransforms(identity);
  slice_service_ = nh_.advertiseService("slice", &SlicerNode::HandleSlice, this);
  ROS_INFO("slicer_node: serving %s (profile '%s', G-code below '%s')",
           slice_service_.getService().c_str(), default_profile_.c_str(), output_dir_.c_str());
}

bool SlicerNode::HandleSlice(Slice::Request& request, Slice::Response& response) {
  const std::string job_id = "job-" + std::to_string(++job_counter_);
  response.job_id = job_id;
  try {
    RunJob(request, job_id, response);
    response.success = true;
    ROS_INFO("%s: %s -> %s, %u layers", job_id.c_str(), response.message.c_str(),
             response.gcode_path.c_str(), response.layer_count);
  } catch (const nps::InputError& e) {
    response.success = false;
    response.message = e.what();
  } catch (const std::exception& e) {
    response.success = false;
    response.message = std::string("internal error: ") + e.what();
  } catch (...) {
    response.success = false;
    response.message = "internal error: unknown exception";
  }
  if (!response.success) ROS_WARN("%s failed: %s", job_id.c_str(), response.message.c_str());
  return true;  // the reply carries the error; false would hide the message from the caller
}

void SlicerNode::PublishTransforms(const geometry_msgs::Pose& part_pose) {
  const ros::Time now = ros::Time::now();
  geometry_msgs::TransformStamped bed;
  bed.header.stamp = now;
  bed.header.frame_id = "world";
  bed.child_frame_id = frame_id_;
  bed.transform.rotation.w = 1.0;
  geometry_msgs::TransformStamped part;
  part.header.stamp = now;
  part.header.frame_id = frame_id_;
  part.child_frame_id = "part";
  if (IsIdentityOrEmpty(part_pose)) {
    part.transform.rotation.w = 1.0;
  } else {
    // The core keeps the part on the bed (z is ignored), so the frame does too.
    part.transform.translation.x = part_pose.position.x;
    part.transform.translation.y = part_pose.position.y;
    const auto& q = part_pose.orientation;
    const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    if (norm > 0.0) {
      part.transform.rotation.x = q.x / norm;
      part.transform.rotation.y = q.y / norm;
      part.transform.rotation.z = q.z / norm;
      part.transform.rotation.w = q.w / norm;
    } else {
      part.transform.rotation.w = 1.0;
    }
  }
  tf_broadcaster_.sendTransform(std::vector<geometry_msgs::TransformStamped>{bed, part});
}

void SlicerNode::PublishMarkers(const nps::SliceResult& result) {
  const visualization_msgs::MarkerArray markers = ToToolpathMarkers(result, frame_id_, ros::Time::now());
  marker_pub_.publish(markers);
}

void SlicerNode::RunJob(const Slice::Request& request, const std::string& job_id,
                       Slice::Response& response) {
  if (request.stream_to_printer) {
    throw nps::InputError("stream_to_printer is not supported yet by slicer_node");
  }
  if (request.skip_collision_check) {
    throw nps::InputError("skip_collision_check is not supported yet by slicer_node");
  }
  const std::string package_dir = nps::default_package_dir();
  const std::string profile = request.profile.empty() ? default_profile_ : request.profile;
  nps::PrintConfig config =
      nps::load_profile(nps::resolve_profile_path(profile, package_dir + "/config/printers"));
  if (!request.options_yaml.empty()) nps::apply_yaml(config, request.options_yaml, "options_yaml");
  ApplyMeshPose(request.mesh_pose, config);

  const std::string mesh_path = ResolveMeshPath(request.mesh_path);
  const std::string stem = mesh_path.empty() ? "mesh" : fs::path(mesh_path).stem().string();
  fs::create_directories(output_dir_);
  const std::string gcode_path = ResolveGcodePath(request.gcode_path, output_dir_, stem + "-" + job_id + ".gcode");
  fs::create_directories(fs::path(gcode_path).parent_path());

  nps::SliceResult result;
  if (!mesh_path.empty()) {
    result = nps::slice_file(mesh_path, config, gcode_path, {}, package_dir);
  } else {
    const auto started = std::chrono::steady_clock::now();
    nps::Slicer slicer(config, package_dir);
    nps::MeshReport report;
    nps::TriangleMesh mesh = ToTriangleMesh(request.mesh, "mesh", &report);
    result = slicer.plan(std::move(mesh));
    result.mesh_report = report;
    for (const std::string& repair : report.repairs) result.notes.insert(result.notes.begin(), "mesh: " + repair);
    slicer.write_gcode(result, gcode_path);
    result.slicing_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  FillSliceResponse(result, response);
  PublishTransforms(request.mesh_pose);
  if (!request.skip_markers) PublishMarkers(result);
  response.gcode_path = gcode_path;
  if (return_gcode_) response.gcode = ReadFile(gcode_path);
  response.message = "sliced " + (mesh_path.empty() ? std::string("the mesh") : mesh_path) +
                     " with profile '" + profile + "'";
  for (const std::string& note : result.notes) response.message += "; " + note;
}

}  // namespace nonplanar_slicer
