// Loads a printer's URDF (urdfdom) into millimetre collision shapes and solves its prismatic joints for a tip position.
#include "nonplanar_slicer/collision/printer_model.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <Eigen/QR>
#include <urdf_parser/urdf_parser.h>

#include "nonplanar_slicer/common/error.hpp"

namespace nps {
namespace {

constexpr const char* kBedFrame = "print_bed";
constexpr const char* kTipFrame = "nozzle_tip";
constexpr const char* kPackagePrefix = "package://nonplanar_slicer/";
constexpr double kMm = 1000.0;  // URDF is in metres, the core in millimetres

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

Vec3 to_mm(const urdf::Vector3& v) { return Vec3(v.x, v.y, v.z) * kMm; }

Eigen::Isometry3d to_isometry_mm(const urdf::Pose& pose) {
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                        .normalized()
                        .toRotationMatrix();
  result.translation() = to_mm(pose.position);
  return result;
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    default: return "of unknown type";
  }
}

// Where a URDF mesh file name points on this machine. Only this package's own meshes can be
// found through package://, because the core has no ROS package path to search.
std::string resolve_mesh_path(const std::string& filename, const std::string& where, const std::string& base_dir,
                              const std::string& package_dir) {
  namespace fs = std::filesystem;
  fs::path path;
  if (starts_with(filename, kPackagePrefix)) {
    path = fs::path(package_dir) / filename.substr(std::strlen(kPackagePrefix));
  } else if (starts_with(filename, "file://")) {
    path = filename.substr(std::strlen("file://"));
  } else if (filename.find("://") != std::string::npos) {
    throw InputError(where + " uses mesh '" + filename + "', which this slicer cannot open; allowed are " +
                     kPackagePrefix + "..., file:///... and file paths (absolute or relative to the URDF)");
  } else {
    path = fs::path(filename);
    if (path.is_relative()) path = fs::path(base_dir) / path;
  }
  std::error_code error;
  if (!fs::is_regular_file(path, error))
    throw InputError(where + " uses mesh '" + filename + "', but '" + path.string() +
                     "' is not a file; the mesh must exist when the printer is loaded");
  return fs::absolute(path, error).lexically_normal().string();
}

void require_positive(double value, const std::string& what, const std::string& where) {
  if (!(value > 0.0))
    throw InputError(where + " has " + what + " " + std::to_string(value) + " mm; it must be greater than 0");
}

CollisionShape to_collision_shape(const urdf::Collision& collision, const std::string& where,
                                  const std::string& base_dir, const std::string& package_dir) {
  if (!collision.geometry) throw InputError(where + " has a <collision> without <geometry>");
  CollisionShape shape;
  shape.origin = to_isometry_mm(collision.origin);
  const urdf::Geometry& geometry = *collision.geometry;
  switch (geometry.type) {
    case urdf::Geometry::BOX:
      shape.type = CollisionShape::Type::Box;
      shape.box_size_mm = to_mm(static_cast<const urdf::Box&>(geometry).dim);
      for (int k = 0; k < 3; ++k) require_positive(shape.box_size_mm[k], "a box edge of", where);
      break;
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      shape.type = CollisionShape::Type::Cylinder;
      shape.radius_mm = cylinder.radius * kMm;
      shape.length_mm = cylinder.length * kMm;
      require_positive(shape.radius_mm, "a cylinder radius of", where);
      require_positive(shape.length_mm, "a cylinder length of", where);
      break;
    }
    case urdf::Geometry::SPHERE:
      shape.type = CollisionShape::Type::Sphere;
      shape.radius_mm = static_cast<const urdf::Sphere&>(geometry).radius * kMm;
      require_positive(shape.radius_mm, "a sphere radius of", where);
      break;
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      shape.type = CollisionShape::Type::Mesh;
      shape.mesh_path = resolve_mesh_path(mesh.filename, where, base_dir, package_dir);
      shape.mesh_scale = Vec3(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      break;
    }
  }
  return shape;
}

std::vector<CollisionShape> collision_shapes(const urdf::Link& link, const std::string& source,
                                             const std::string& base_dir, const std::string& package_dir) {
  std::vector<urdf::CollisionSharedPtr> collisions = link.collision_array;
  if (collisions.empty() && link.collision) collisions.push_back(link.collision);
  std::vector<CollisionShape> shapes;
  const std::string where = "printer URDF '" + source + "': link '" + link.name + "'";
  for (const auto& collision : collisions)
    if (collision) shapes.push_back(to_collision_shape(*collision, where, base_dir, package_dir));
  return shapes;
}

}  // namespace

PrinterModel PrinterModel::from_urdf_string(const std::string& urdf, const std::string& source,
                                            const std::string& base_dir, const std::string& package_dir) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf);
  if (!model)
    throw InputError("printer URDF '" + source +
                     "' does not parse (urdfdom's reason is printed above); it must be a URDF <robot> "
                     "with links and joints forming one tree");
  for (const char* frame : {kBedFrame, kTipFrame})
    if (!model->getLink(frame))
      throw InputError("printer URDF '" + source + "' has no link '" + frame + "'; it needs '" + kBedFrame +
                       "' (the G-code origin on the bed surface) and '" + kTipFrame + "' (the point that prints)");

  PrinterModel printer;
  printer.name_ = model->getName();
  printer.root_ = model->getRoot()->name;
  // The joints map is sorted by name, so the solved joints come out in the same order on every
  // load: the output stays deterministic.
  for (const auto& [name, urdf_joint] : model->joints_) {
    const int type = urdf_joint->type;
    if (type != urdf::Joint::FIXED && type != urdf::Joint::PRISMATIC)
      throw InputError("printer URDF '" + source + "': joint '" + name + "' is " + joint_type_name(type) +
                       "; a printer model allows fixed and prismatic joints only");
    Joint joint;
    joint.name = name;
    joint.parent = urdf_joint->parent_link_name;
    joint.child = urdf_joint->child_link_name;
    joint.origin = to_isometry_mm(urdf_joint->parent_to_joint_origin_transform);
    joint.prismatic = type == urdf::Joint::PRISMATIC;
    if (joint.prismatic) {
      const Vec3 axis(urdf_joint->axis.x, urdf_joint->axis.y, urdf_joint->axis.z);
      if (axis.norm() < 1e-12)
        throw InputError("printer URDF '" + source + "': prismatic joint '" + name +
                         "' has a zero axis; give it a direction, <axis xyz=\"1 0 0\"/> say");
      joint.axis = axis.normalized();
      if (urdf_joint->mimic) {
        joint.mimic = urdf_joint->mimic->joint_name;
        joint.mimic_multiplier = urdf_joint->mimic->multiplier;
        joint.mimic_offset_mm = urdf_joint->mimic->offset * kMm;
      } else {
        printer.moving_joints_.push_back(name);
      }
    }
    printer.joint_to_child_[joint.child] = joint;
  }
  for (const auto& [child, joint] : printer.joint_to_child_) {
    if (joint.mimic.empty()) continue;
    const urdf::JointConstSharedPtr followed = model->getJoint(joint.mimic);
    if (!followed || followed->type != urdf::Joint::PRISMATIC || followed->mimic)
      throw InputError("printer URDF '" + source + "': joint '" + joint.name + "' mimics '" + joint.mimic +
                       "', which is not a prismatic joint of its own; a mimic must follow a prismatic joint "
                       "that is not a mimic itself");
  }

  for (const auto& [name, link] : model->links_) {
    std::vector<CollisionShape> shapes = collision_shapes(*link, source, base_dir, package_dir);
    if (!shapes.empty()) printer.links_.push_back(PrinterLink{name, std::move(shapes)});
  }
  if (printer.links_.empty())
    throw InputError("printer URDF '" + source +
                     "' has no collision geometry; at least one link (the nozzle, say) needs a <collision> "
                     "with a box, cylinder, sphere or mesh");

  Eigen::MatrixXd a;
  printer.tip_map(&printer.tip_offset_mm_, &a);
  const std::string singular = "the joints of '" + printer.name_ +
                               "' cannot move the nozzle tip in x, y and z (printer URDF '" + source +
                               "'); it needs three prismatic joints along independent axes between '" +
                               kBedFrame + "' and '" + kTipFrame + "'";
  if (a.cols() < 3) throw InputError(singular);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> decomposition(a);
  decomposition.setThreshold(1e-9);
  if (decomposition.rank() < 3) throw InputError(singular);
  printer.tip_solver_ = decomposition.pseudoInverse();
  return printer;
}

PrinterModel PrinterModel::from_urdf_file(const std::string& path, const std::string& package_dir) {
  std::ifstream file(path, std::ios::binary);
  if (!file)
    throw InputError("printer URDF '" + path + "' cannot be opened: " + std::strerror(errno) +
                     "; give the path of a readable URDF file (urdf/ultimaker2.urdf, say)");
  std::ostringstream text;
  text << file.rdbuf();
  std::string base_dir = std::filesystem::path(path).parent_path().string();
  if (base_dir.empty()) base_dir = ".";
  return from_urdf_string(text.str(), path, base_dir, package_dir);
}

std::map<std::string, double> PrinterModel::joint_values(const Vec3& tip_mm) const {
  if (tip_solver_.size() == 0)
    throw InputError("the joints of '" + name_ + "' cannot move the nozzle tip in x, y and z (no printer loaded)");
  const Eigen::VectorXd q = tip_solver_ * (tip_mm - tip_offset_mm_);
  std::map<std::string, double> values;
  for (const auto& [child, joint] : joint_to_child_)
    if (joint.prismatic) values[joint.name] = joint_value(joint, q);
  return values;
}

std::vector<Eigen::Isometry3d> PrinterModel::link_poses(const Vec3& tip_mm) const {
  if (tip_solver_.size() == 0)
    throw InputError("the joints of '" + name_ + "' cannot move the nozzle tip in x, y and z (no printer loaded)");
  const Eigen::VectorXd q = tip_solver_ * (tip_mm - tip_offset_mm_);
  const Eigen::Isometry3d root_to_bed = root_pose(kBedFrame, q).inverse();
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(links_.size());
  for (const PrinterLink& link : links_) poses.push_back(root_to_bed * root_pose(link.name, q));
  return poses;
}

double PrinterModel::joint_value(const Joint& joint, const Eigen::VectorXd& q) const {
  if (!joint.prismatic) return 0.0;
  const std::string& solved = joint.mimic.empty() ? joint.name : joint.mimic;
  for (std::size_t i = 0; i < moving_joints_.size(); ++i)
    if (moving_joints_[i] == solved) {
      const double value = q[static_cast<Eigen::Index>(i)];
      return joint.mimic.empty() ? value : joint.mimic_multiplier * value + joint.mimic_offset_mm;
    }
  return 0.0;
}

Eigen::Isometry3d PrinterModel::root_pose(const std::string& link, const Eigen::VectorXd& q) const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  std::string current = link;
  // URDF guarantees a tree with one root, so this walk ends at root_.
  while (current != root_) {
    const auto found = joint_to_child_.find(current);
    if (found == joint_to_child_.end()) break;
    const Joint& joint = found->second;
    Eigen::Isometry3d step = joint.origin;
    if (joint.prismatic) step.translate(joint.axis * joint_value(joint, q));
    pose = step * pose;
    current = joint.parent;
  }
  return pose;
}

Eigen::Vector3d PrinterModel::tip_in_bed(const Eigen::VectorXd& q) const {
  return (root_pose(kBedFrame, q).inverse() * root_pose(kTipFrame, q)).translation();
}

void PrinterModel::tip_map(Eigen::Vector3d* offset, Eigen::MatrixXd* a) const {
  // Fixed and prismatic joints only: the rotations do not depend on q, so the tip is affine in
  // q and q = 0 plus one unit step per joint gives the whole map exactly.
  const auto n = static_cast<Eigen::Index>(moving_joints_.size());
  *offset = tip_in_bed(Eigen::VectorXd::Zero(n));
  a->resize(3, n);
  for (Eigen::Index i = 0; i < n; ++i)
    a->col(i) = tip_in_bed(Eigen::VectorXd::Unit(n, i)) - *offset;
}

}  // namespace nps
