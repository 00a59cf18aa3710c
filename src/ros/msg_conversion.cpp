// Conversions between ROS messages (SI units) and the core's types (millimetres, degrees).
#include "nonplanar_slicer/ros/msg_conversion.hpp"

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "nonplanar_slicer/common/error.hpp"

namespace nonplanar_slicer {
namespace {

constexpr double kMmPerM = 1000.0;
constexpr double kRadPerDeg = M_PI / 180.0;

}  // namespace

nps::FacetSoup ToFacetSoup(const shape_msgs::Mesh& mesh, const std::string& source) {
  if (mesh.triangles.empty()) {
    throw nps::InputError(source + ": the mesh has no triangles (give mesh_path or a mesh with triangles)");
  }
  nps::FacetSoup soup;
  soup.facets.reserve(mesh.triangles.size());
  soup.normals.assign(mesh.triangles.size(), nps::Vec3f::Zero());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    std::array<nps::Vec3f, 3> facet;
    for (int c = 0; c < 3; ++c) {
      const uint32_t index = mesh.triangles[t].vertex_indices[static_cast<std::size_t>(c)];
      if (index >= mesh.vertices.size()) {
        throw nps::InputError(source + ": triangle " + std::to_string(t) + " refers to vertex " +
                              std::to_string(index) + ", but the mesh has " +
                              std::to_string(mesh.vertices.size()) + " vertices");
      }
      const geometry_msgs::Point& p = mesh.vertices[index];
      facet[static_cast<std::size_t>(c)] = nps::Vec3f(static_cast<float>(p.x * kMmPerM),
                                                      static_cast<float>(p.y * kMmPerM),
                                                      static_cast<float>(p.z * kMmPerM));
    }
    soup.facets.push_back(facet);
  }
  return soup;
}

nps::TriangleMesh ToTriangleMesh(const shape_msgs::Mesh& mesh, const std::string& source,
                                 nps::MeshReport* report) {
  return nps::build_mesh(ToFacetSoup(mesh, source), report);
}

bool IsIdentityOrEmpty(const geometry_msgs::Pose& pose) {
  const bool no_shift = pose.position.x == 0.0 && pose.position.y == 0.0 && pose.position.z == 0.0;
  const geometry_msgs::Quaternion& q = pose.orientation;
  const bool empty_rotation = q.x == 0.0 && q.y == 0.0 && q.z == 0.0 && (q.w == 0.0 || q.w == 1.0);
  return no_shift && empty_rotation;
}

void ApplyMeshPose(const geometry_msgs::Pose& pose, nps::PrintConfig& config) {
  if (IsIdentityOrEmpty(pose)) return;
  const geometry_msgs::Quaternion& q = pose.orientation;
  Eigen::Quaterniond rotation(q.w, q.x, q.y, q.z);
  if (q.x == 0.0 && q.y == 0.0 && q.z == 0.0 && q.w == 0.0) rotation = Eigen::Quaterniond::Identity();
  if (!std::isfinite(rotation.norm()) || rotation.norm() < 1e-9) {
    throw nps::InputError("mesh_pose: the orientation is not a usable quaternion");
  }
  // R = Rz(yaw) * Ry(pitch) * Rx(roll): the core rotates about X, then Y, then Z.
  const Eigen::Vector3d zyx = rotation.normalized().toRotationMatrix().eulerAngles(2, 1, 0);
  config.center_on_bed = false;
  config.rotation_deg = {zyx.z() / kRadPerDeg, zyx.y() / kRadPerDeg, zyx.x() / kRadPerDeg};
  config.translation_mm = {pose.position.x * kMmPerM, pose.position.y * kMmPerM, 0.0};
}

SurfaceReport ToSurfaceReport(const nps::NonplanarSurface& surface) {
  constexpr double kM2PerMm2 = 1e-6;
  SurfaceReport report;
  report.id = static_cast<uint32_t>(surface.id);
  report.area = surface.area_mm2 * kM2PerMm2;
  report.z_min = surface.z_min_mm / kMmPerM;
  report.z_max = surface.z_max_mm / kMmPerM;
  report.max_slope = surface.max_slope_deg * kRadPerDeg;
  report.verdict = nps::verdict_name(surface.verdict);
  report.area_kept = surface.kept_area_mm2 * kM2PerMm2;
  report.reason = surface.reason;
  return report;
}

void FillSliceResponse(const nps::SliceResult& result, Slice::Response& response) {
  response.layer_count = static_cast<uint32_t>(result.layers.size());
  response.surfaces.clear();
  response.surfaces.reserve(result.surfaces.size());
  for (const nps::NonplanarSurface& surface : result.surfaces) {
    response.surfaces.push_back(ToSurfaceReport(surface));
  }
  response.estimated_print_time = result.gcode.estimated_time_s;
  response.filament_used = result.gcode.filament_mm / kMmPerM;
  response.slicing_time = result.slicing_time_s;
  response.collision_count = static_cast<uint32_t>(result.head_collisions.size());
}

}  // namespace nonplanar_slicer
