// The slicer's ROS node: reads its parameters and answers /slice and /slice_action with the core
// pipeline.
#include "nonplanar_slicer/ros/slicer_node.hpp"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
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
#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "nonplanar_slicer/pipeline/part_arrangement.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "nonplanar_slicer/ros/marker_conversion.hpp"
#include "nonplanar_slicer/ros/msg_conversion.hpp"
#include "nonplanar_slicer/ros/toolpath_conversion.hpp"

namespace nonplanar_slicer {
namespace {

namespace fs = std::filesystem;

// How long stream_to_printer waits to hear of a printer driver before it refuses.
constexpr double kDriverStatusWaitS = 2.0;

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

// The service request of an action goal (the same fields).
Slice::Request ToSliceRequest(const SliceGoal& goal) {
  Slice::Request request;
  request.mesh_path = goal.mesh_path;
  request.mesh = goal.mesh;
  request.mesh_pose = goal.mesh_pose;
  request.profile = goal.profile;
  request.options_yaml = goal.options_yaml;
  request.gcode_path = goal.gcode_path;
  request.stream_to_printer = goal.stream_to_printer;
  request.skip_markers = goal.skip_markers;
  request.skip_collision_check = goal.skip_collision_check;
  request.parts = goal.parts;
  request.return_toolpath = goal.return_toolpath;
  return request;
}

// The action result of a service response (the same fields).
SliceResult ToSliceResult(const Slice::Response& response) {
  SliceResult result;
  result.success = response.success;
  result.message = response.message;
  result.job_id = response.job_id;
  result.gcode_path = response.gcode_path;
  result.gcode = response.gcode;
  result.layer_count = response.layer_count;
  result.surfaces = response.surfaces;
  result.estimated_print_time = response.estimated_print_time;
  result.filament_used = response.filament_used;
  result.slicing_time = response.slicing_time;
  result.collision_count = response.collision_count;
  result.toolpath = response.toolpath;
  return result;
}

// The parts of a request with several, each read and given the placement of its pose.
std::vector<nps::JobPart> ToJobParts(const std::vector<SlicePart>& parts, const nps::PrintConfig& config) {
  std::vector<nps::JobPart> job_parts;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    nps::JobPart part;
    const std::string path = ResolveMeshPath(parts[i].mesh_path);
    part.name = path.empty() ? "parts[" + std::to_string(i) + "]" : path;
    if (!path.empty()) {
      nps::MeshLimits limits;
      limits.max_facets = config.max_facets;
      limits.max_file_size_mb = config.max_file_size_mb;
      part.mesh = nps::load_mesh(path, &part.mesh_report, limits);
    } else {
      if (static_cast<long double>(parts[i].mesh.triangles.size()) > static_cast<long double>(config.max_facets)) {
        throw nps::InputError(part.name + ": has " + std::to_string(parts[i].mesh.triangles.size()) +
                              " triangles, over the limit max_facets = " + std::to_string(config.max_facets));
      }
      part.mesh = ToTriangleMesh(parts[i].mesh, part.name, &part.mesh_report);
    }
    nps::PrintConfig own = config;
    try {
      ApplyMeshPose(parts[i].pose, own);
    } catch (const nps::InputError& error) {
      throw nps::InputError(part.name + ": " + error.what());
    }
    part.placement = nps::part_placement(own);
    job_parts.push_back(std::move(part));
  }
  return job_parts;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Where the node finds config/ and urdf/: $NPS_SHARE_DIR when set, else the package as ROS finds
// it (the source tree from a devel space, share/nonplanar_slicer from an install space), else
// the source tree the core was built from.
std::string NodePackageDir() {
  if (const char* dir = std::getenv("NPS_SHARE_DIR")) return dir;
  const std::string found = ros::package::getPath("nonplanar_slicer");
  return found.empty() ? nps::default_package_dir() : found;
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
    : nh_(std::move(nh)), private_nh_(std::move(private_nh)), package_dir_(NodePackageDir()) {
  private_nh_.param<std::string>("profile", default_profile_, "ultimaker2");
  private_nh_.param<std::string>("output_dir", output_dir_, "/tmp/nonplanar_slicer");
  private_nh_.param<bool>("return_gcode", return_gcode_, false);
  private_nh_.param<std::string>("frame_id", frame_id_, "print_bed");
  private_nh_.param<std::string>("printhead_urdf", printhead_urdf_, "");
  private_nh_.param<bool>("use_robot_description", use_robot_description_, false);
  private_nh_.param<bool>("publish_bed_frame", publish_bed_frame_, true);
  bool head_joint_states = false;
  double head_animation_speed = 10.0;
  private_nh_.param<bool>("head_joint_states", head_joint_states, false);
  private_nh_.param<double>("head_animation_speed", head_animation_speed, 10.0);
  if (head_joint_states) {
    std::shared_ptr<const nps::PrinterModel> printer;
    try {
      printer = RobotDescriptionPrinter();
      if (!printer) {
        nps::PrintConfig config =
            nps::load_profile(nps::resolve_profile_path(default_profile_, package_dir_ + "/config/printers"));
        if (!printhead_urdf_.empty()) config.printhead_urdf = printhead_urdf_;
        printer = std::make_shared<nps::PrinterModel>(
            nps::PrinterModel::from_urdf_file(nps::printhead_urdf_path(config, package_dir_), package_dir_));
      }
    } catch (const std::exception& e) {
      ROS_ERROR("slicer_node: ~head_joint_states needs the printer's URDF: %s", e.what());
    }
    // The head parked 50 mm above the bed's origin until a job moves it.
    head_joint_states_ = std::make_unique<HeadJointStates>(nh_, printer, head_animation_speed, 30.0,
                                                           nps::Vec3(0.0, 0.0, 50.0));
  }
  marker_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("toolpath_markers", 1, true);
  toolpath_pub_ = private_nh_.advertise<Toolpath>("toolpath", 1, true);
  geometry_msgs::Pose identity;
  identity.orientation.w = 1.0;
  PublishTransforms(identity);
  started_at_s_ = static_cast<long>(ros::WallTime::now().sec);
  ros::NodeHandle stream_nh(nh_);
  stream_nh.setCallbackQueue(&stream_queue_);
  streamer_ = std::make_unique<GcodeStreamer>(stream_nh);
  stream_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &stream_queue_);
  stream_spinner_->start();
  slice_service_ = nh_.advertiseService("slice", &SlicerNode::HandleSlice, this);
  // The action's goal and cancel topics get their own queue and thread, so a cancel arrives even
  // while the main thread is busy with a /slice call; the goals run on the server's own thread.
  ros::NodeHandle action_nh(nh_);
  action_nh.setCallbackQueue(&action_queue_);
  action_server_ = std::make_unique<SliceActionServer>(
      action_nh, "slice_action", [this](const SliceGoalConstPtr& goal) { ExecuteSliceAction(goal); },
      false);
  action_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &action_queue_);
  action_spinner_->start();
  action_server_->start();
  ROS_INFO("slicer_node: serving %s and %s (profile '%s', G-code below '%s')",
           slice_service_.getService().c_str(), action_nh.resolveName("slice_action").c_str(),
           default_profile_.c_str(), output_dir_.c_str());
}

SlicerNode::~SlicerNode() {
  // Stops and joins the goal thread first (a running job sees ros::ok() false and cancels).
  if (action_server_) action_server_->shutdown();
  action_server_.reset();
  if (action_spinner_) action_spinner_->stop();
  if (stream_spinner_) stream_spinner_->stop();
}

bool SlicerNode::HandleSlice(Slice::Request& request, Slice::Response& response) {
  RunGuardedJob(request, {}, response);
  return true;  // the reply carries the error; false would hide the message from the caller
}

void SlicerNode::ExecuteSliceAction(const SliceGoalConstPtr& goal) {
  SliceActionServer& server = *action_server_;
  // Feedback at most every 50 ms, plus on each change of stage and at 100 %; the fraction never
  // goes back (the head review may plan again).
  constexpr auto kFeedbackPeriod = std::chrono::milliseconds(50);
  std::string last_stage;
  double last_fraction = 0.0;
  auto last_sent = std::chrono::steady_clock::time_point{};
  const nps::ProgressCallback progress = [&](const nps::Progress& p) {
    last_fraction = std::max(last_fraction, std::min(1.0, p.fraction));
    const auto now = std::chrono::steady_clock::now();
    if (p.stage != last_stage || now - last_sent >= kFeedbackPeriod || p.fraction >= 1.0) {
      SliceFeedback feedback;
      feedback.stage = p.stage;
      feedback.fraction = last_fraction;
      feedback.layer = p.layer;
      server.publishFeedback(feedback);
      last_stage = p.stage;
      last_sent = now;
    }
    return !server.isPreemptRequested() && ros::ok();
  };
  Slice::Response response;
  const JobOutcome outcome = RunGuardedJob(ToSliceRequest(*goal), progress, response);
  const SliceResult result = ToSliceResult(response);
  switch (outcome) {
    case JobOutcome::kSucceeded: {
      if (last_stage != "done") {  // the mesh-message path has no "done" stage of its own
        SliceFeedback feedback;
        feedback.stage = "done";
        feedback.fraction = 1.0;
        feedback.layer = -1;
        server.publishFeedback(feedback);
      }
      server.setSucceeded(result, result.message);
      break;
    }
    case JobOutcome::kCancelled:
      server.setPreempted(result, result.message);
      break;
    case JobOutcome::kFailed:
      server.setAborted(result, result.message);
      break;
  }
}

SlicerNode::JobOutcome SlicerNode::RunGuardedJob(const Slice::Request& request,
                                                 const nps::ProgressCallback& progress,
                                                 Slice::Response& response) {
  std::lock_guard<std::mutex> lock(job_mutex_);
  // The job's buffers (tens of MB for a large part) are freed on the way out; the allocator's
  // arenas (one per thread the job ran on) would otherwise keep them, and the node, serving
  // for hours, would stand at the largest job's size. So they go back to the system.
  struct ReleaseFreedMemory {
    ~ReleaseFreedMemory() { malloc_trim(0); }
  } release;
  const std::string job_id = "job-" + std::to_string(++job_counter_);
  response.job_id = job_id;
  JobOutcome outcome = JobOutcome::kFailed;
  try {
    RunJob(request, job_id, progress, response);
    response.success = true;
    outcome = JobOutcome::kSucceeded;
    ROS_INFO("%s: %s -> %s, %u layers", job_id.c_str(), response.message.c_str(),
             response.gcode_path.c_str(), response.layer_count);
  } catch (const nps::Cancelled&) {
    response.success = false;
    response.message = "cancelled";
    response.gcode_path.clear();
    outcome = JobOutcome::kCancelled;
    ROS_INFO("%s cancelled", job_id.c_str());
    return outcome;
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
  return outcome;
}

std::shared_ptr<const nps::PrinterModel> SlicerNode::RobotDescriptionPrinter() const {
  if (!use_robot_description_) return nullptr;
  std::string urdf;
  if (!nh_.getParam("robot_description", urdf) || urdf.empty()) {
    throw nps::InputError("~use_robot_description is set, but the parameter '" + nh_.resolveName("robot_description") +
                          "' holds no URDF; load one (as robot_state_publisher does) or unset it");
  }
  return std::make_shared<nps::PrinterModel>(
      nps::PrinterModel::from_urdf_string(urdf, "robot_description", package_dir_, package_dir_));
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
  std::vector<geometry_msgs::TransformStamped> transforms{part};
  if (publish_bed_frame_) transforms.push_back(bed);
  tf_broadcaster_.sendTransform(transforms);
}

void SlicerNode::PublishMarkers(const nps::SliceResult& result) {
  const visualization_msgs::MarkerArray markers = ToToolpathMarkers(result, frame_id_, ros::Time::now());
  marker_pub_.publish(markers);
}

void SlicerNode::PublishToolpath(const nps::ParsedGcode& parsed, const std::string& gcode_text,
                                 const std::string& job_id, const nps::PrintConfig& config, Toolpath* copy) {
  Toolpath toolpath = ToToolpath(parsed, gcode_text, frame_id_, config.filament_diameter_mm);
  toolpath.header.stamp = ros::Time::now();
  toolpath.job_id = job_id;
  toolpath_pub_.publish(toolpath);
  if (copy) *copy = std::move(toolpath);
}

void SlicerNode::CheckPrinterReady() const {
  // No driver, no stream: the driver latches its status, so one arrives soon after it is up.
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(kDriverStatusWaitS);
  while (!streamer_->last_status() && ros::WallTime::now() < give_up && ros::ok()) ros::WallDuration(0.05).sleep();
  if (!streamer_->last_status()) {
    throw nps::InputError("stream_to_printer: no printer driver publishes " + nh_.resolveName("printer/status") +
                          " (none heard for " + std::to_string(static_cast<int>(kDriverStatusWaitS)) +
                          " s); start one, e.g. roslaunch nonplanar_slicer driver.launch port:=/dev/ttyACM0");
  }
  // A printer prints one job at a time: refuse before slicing rather than after.
  if (streamer_->outcome() == GcodeStreamer::Outcome::kRunning) {
    throw nps::InputError("stream_to_printer: the printer is still busy with " + streaming_job_ +
                          "; wait until it is done, or cancel it (rosservice call " +
                          nh_.resolveName("printer/cancel") + ")");
  }
}

std::string SlicerNode::StreamToPrinter(const std::string& job_id, const std::string& gcode_path) {
  std::ifstream in(gcode_path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  // The node's start time in the id keeps it apart from the same job number of an earlier run
  // of this node, which the driver may still remember.
  const std::string stream_id = ros::this_node::getName() + "/" + job_id + "@" + std::to_string(started_at_s_);
  streamer_->Start(stream_id, std::move(lines));
  streaming_job_ = stream_id;
  return stream_id;
}

void SlicerNode::RunJob(const Slice::Request& request, const std::string& job_id,
                        const nps::ProgressCallback& progress, Slice::Response& response) {
  if (request.stream_to_printer) CheckPrinterReady();
  const std::string profile = request.profile.empty() ? default_profile_ : request.profile;
  nps::PrintConfig config =
      nps::load_profile(nps::resolve_profile_path(profile, package_dir_ + "/config/printers"));
  if (!printhead_urdf_.empty()) config.printhead_urdf = printhead_urdf_;
  if (!request.options_yaml.empty()) nps::apply_yaml(config, request.options_yaml, "options_yaml");
  // The URDF head check is skipped; the cone, part of finding the surfaces, still judges.
  if (request.skip_collision_check) config.collision_model = nps::CollisionModel::Cone;
  ApplyMeshPose(request.mesh_pose, config);
  if (!request.parts.empty() && (!request.mesh_path.empty() || !request.mesh.triangles.empty())) {
    throw nps::InputError("parts: give the job's meshes either as mesh_path / mesh or as the list parts, not both");
  }
  // Several parts are placed before planning; the slicer then leaves the merged mesh where it is.
  nps::Slicer slicer(request.parts.empty() ? config : nps::config_for_arranged_mesh(config), package_dir_);
  slicer.use_printer(RobotDescriptionPrinter());
  // 1 mm cubes: enough to see what the head was tested against, small enough for rviz.
  if (!request.skip_markers) slicer.keep_printed_volume(1.0);

  const std::string mesh_path = ResolveMeshPath(request.mesh_path);
  const std::string stem =
      !request.parts.empty() ? "parts" : mesh_path.empty() ? "mesh" : fs::path(mesh_path).stem().string();
  fs::create_directories(output_dir_);
  const std::string gcode_path = ResolveGcodePath(request.gcode_path, output_dir_, stem + "-" + job_id + ".gcode");
  fs::create_directories(fs::path(gcode_path).parent_path());

  nps::SliceResult result;
  if (!request.parts.empty()) {
    result = nps::slice_parts(ToJobParts(request.parts, config), config, slicer, gcode_path, progress);
  } else if (!mesh_path.empty()) {
    result = nps::slice_file(mesh_path, slicer, gcode_path, progress);
  } else {
    const auto started = std::chrono::steady_clock::now();
    nps::MeshReport report;
    nps::report_progress(progress, {"read", 0.0, -1});
    // The message is in memory already, but the slicer's own structures would grow from it.
    if (static_cast<long double>(request.mesh.triangles.size()) > static_cast<long double>(config.max_facets)) {
      throw nps::InputError("mesh: has " + std::to_string(request.mesh.triangles.size()) +
                            " triangles, over the limit max_facets = " + std::to_string(config.max_facets) +
                            "; raise the option max_facets to slice it");
    }
    nps::TriangleMesh mesh = ToTriangleMesh(request.mesh, "mesh", &report);
    try {
      result = slicer.plan(std::move(mesh), progress);
    } catch (const nps::InputError& error) {
      throw nps::InputError(std::string("mesh: ") + error.what());
    }
    result.mesh_report = report;
    for (const std::string& repair : report.repairs) result.notes.insert(result.notes.begin(), "mesh: " + repair);
    slicer.write_gcode(result, gcode_path, progress);
    result.slicing_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  FillSliceResponse(result, response);
  PublishTransforms(request.mesh_pose);
  if (!request.skip_markers) PublishMarkers(result);
  // The written G-code is what the printer runs: the head playback and the toolpath follow it.
  std::string gcode_text = ReadFile(gcode_path);
  const nps::ParsedGcode parsed = nps::read_gcode_text(gcode_text, gcode_path);
  if (head_joint_states_) {
    if (slicer.printer()) head_joint_states_->SetPrinter(slicer.printer());
    head_joint_states_->Play(parsed.moves);
  }
  PublishToolpath(parsed, gcode_text, job_id, config, request.return_toolpath ? &response.toolpath : nullptr);
  response.gcode_path = gcode_path;
  if (return_gcode_) response.gcode = std::move(gcode_text);
  response.message = "sliced " + (mesh_path.empty() ? std::string("the mesh") : mesh_path) +
                     " with profile '" + profile + "'";
  if (request.stream_to_printer) {
    response.message += "; streaming to " + nh_.resolveName("printer/gcode") + " as job " +
                        StreamToPrinter(job_id, gcode_path) + " (progress on " +
                        nh_.resolveName("printer/status") + ")";
  }
  for (const std::string& note : result.notes) response.message += "; " + note;
}

}  // namespace nonplanar_slicer
