// The printer as URDF describes it: links with collision shapes, and where each link is when
// the nozzle tip is at a given point of the print.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "nonplanar_slicer/geometry/point.hpp"

namespace nps {

// One collision element of a link, in millimetres, in the link's frame.
struct CollisionShape {
  enum class Type { Box, Cylinder, Sphere, Mesh };
  Type type = Type::Box;
  Vec3 box_size_mm = Vec3::Zero();  // Box: full edge lengths
  double radius_mm = 0.0;           // Cylinder, Sphere
  double length_mm = 0.0;           // Cylinder, along its z axis
  std::string mesh_path;            // Mesh: absolute path of the file
  Vec3 mesh_scale = Vec3::Ones();   // Mesh: URDF scale (the file is in metres, as URDF wants)
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // translation in mm
};

struct PrinterLink {
  std::string name;
  std::vector<CollisionShape> shapes;
};

// Frames the URDF must have: 'print_bed' (the G-code origin: x, y on the bed, z = 0 on its
// surface) and 'nozzle_tip' (the point that prints). Joints that move the tip against the bed
// (prismatic 'x', 'y', 'z' on a Cartesian printer; which link each moves is the URDF's business)
// are solved for; fixed joints are followed; other joint types are refused.
class PrinterModel {
 public:
  // Parses URDF text; 'source' names it in errors; mesh file names ("package://nonplanar_slicer/
  // urdf/meshes/x.stl", "file:///...", absolute or relative to 'base_dir') are resolved.
  // Throws InputError for URDF that does not parse, lacks the two frames, or has no collision
  // geometry at all.
  static PrinterModel from_urdf_string(const std::string& urdf, const std::string& source,
                                       const std::string& base_dir, const std::string& package_dir);
  static PrinterModel from_urdf_file(const std::string& path, const std::string& package_dir);

  const std::string& name() const { return name_; }
  // The links that have collision geometry.
  const std::vector<PrinterLink>& links() const { return links_; }

  // The joint values that put the nozzle tip at 'tip_mm' (print_bed frame, mm; prismatic joints
  // in mm, as in the G-code).
  std::map<std::string, double> joint_values(const Vec3& tip_mm) const;

  // The pose of each of links() in the print_bed frame (mm) with the tip at 'tip_mm'.
  std::vector<Eigen::Isometry3d> link_poses(const Vec3& tip_mm) const;

 private:
  struct Joint {
    std::string name, parent, child;
    Eigen::Isometry3d origin;  // parent -> joint frame, mm
    Vec3 axis = Vec3::UnitX();
    bool prismatic = false;
    // URDF <mimic>: this joint follows 'mimic' (value = multiplier * that + offset) and is not
    // solved for; a crossed-rod gantry needs it for the rod that moves with the head in one axis.
    std::string mimic;
    double mimic_multiplier = 1.0;
    double mimic_offset_mm = 0.0;
  };
  // Pose of 'link' in the root frame for joint values 'q' (index-aligned with moving_joints_).
  Eigen::Isometry3d root_pose(const std::string& link, const Eigen::VectorXd& q) const;
  Eigen::Vector3d tip_in_bed(const Eigen::VectorXd& q) const;
  // The value of the prismatic joint 'joint' (mm) for the solved joint values 'q'.
  double joint_value(const Joint& joint, const Eigen::VectorXd& q) const;
  // The linear map from the solved joint values to the tip in the bed frame: tip = offset + A q.
  void tip_map(Eigen::Vector3d* offset, Eigen::MatrixXd* a) const;

  std::string name_;
  std::string root_;
  std::vector<PrinterLink> links_;
  std::map<std::string, Joint> joint_to_child_;  // child link -> the joint above it
  std::vector<std::string> moving_joints_;        // prismatic joints, in URDF order
  // tip = tip_offset_mm_ + A q, solved once at load: q = tip_solver_ (tip - tip_offset_mm_).
  Eigen::Vector3d tip_offset_mm_ = Eigen::Vector3d::Zero();
  Eigen::MatrixXd tip_solver_;
};

}  // namespace nps
