// The arm's links (FCL) against the OctoMap of what was printed before each trajectory point.
#include "nonplanar_slicer/arm/arm_collision.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include <fcl/geometry/octree/octree.h>
#include <fcl/narrowphase/collision.h>

#include "nonplanar_slicer/collision/fcl_geometry.hpp"
#include "nonplanar_slicer/collision/printed_volume.hpp"
#include "nonplanar_slicer/common/error.hpp"

namespace nps {
namespace {

struct Bead {
  Vec3 from, to;
  double width_mm;
};

struct PlacedShape {
  std::size_t link;
  Eigen::Isometry3d origin;  // in the link frame, mm
  std::unique_ptr<fcl::CollisionObjectd> object;
  std::vector<Vec3> corners;  // of the shape's box, in the link frame (for the travel bound)
};

std::vector<Vec3> BoxCorners(const CollisionShape& shape) {
  Vec3 half;
  switch (shape.type) {
    case CollisionShape::Type::Box: half = 0.5 * shape.box_size_mm; break;
    case CollisionShape::Type::Cylinder: half = Vec3(shape.radius_mm, shape.radius_mm, 0.5 * shape.length_mm); break;
    default: half = Vec3::Constant(shape.radius_mm);
  }
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) {
    corners.push_back(shape.origin * Vec3((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(),
                                          (i & 4 ? 1 : -1) * half.z()));
  }
  return corners;
}

class ArmSweep {
 public:
  ArmSweep(const ArmModel& arm, const ArmCellOptions& cell, const ArmCollisionOptions& options)
      : arm_(arm), bed_from_base_(cell.bed_pose.inverse()), options_(options), volume_(options.voxel_mm) {
    for (std::size_t l = 0; l < arm.chain_links().size(); ++l) {
      const std::string& name = arm.chain_links()[l];
      if (std::find(options.unchecked_links.begin(), options.unchecked_links.end(), name) !=
          options.unchecked_links.end()) {
        continue;
      }
      for (const CollisionShape& shape : arm.link_shapes()[l]) {
        shapes_.push_back({l, shape.origin, std::make_unique<fcl::CollisionObjectd>(to_fcl_geometry(shape)),
                           BoxCorners(shape)});
      }
    }
  }

  void add(const Bead& bead) { pending_.push_back(bead); }

  // Puts the pending beads into the volume (and the tree FCL sees).
  void flush() {
    if (pending_.empty()) return;
    for (const Bead& b : pending_) {
      volume_.add_extrusion(b.from, b.to, b.width_mm, options_.bead_height_mm);
      const double reach = 0.5 * b.width_mm + options_.voxel_mm;
      lo_ = lo_.cwiseMin(b.from.cwiseMin(b.to) - Vec3(reach, reach, options_.bead_height_mm + options_.voxel_mm));
      hi_ = hi_.cwiseMax(b.from.cwiseMax(b.to) + Vec3::Constant(reach));
    }
    pending_.clear();
    tree_ = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::OcTreed>(volume_.tree()));
  }

  // The link poses in the print_bed frame, mm.
  std::vector<Eigen::Isometry3d> poses(const Eigen::VectorXd& q) const {
    std::vector<Eigen::Isometry3d> out = arm_.link_poses(q);
    for (Eigen::Isometry3d& pose : out) {
      pose = bed_from_base_ * pose;
      pose.translation() *= 1e3;
    }
    return out;
  }

  // How far any shape's box corner moves from pose set 'a' to 'b' (mm).
  double travel(const std::vector<Eigen::Isometry3d>& a, const std::vector<Eigen::Isometry3d>& b) const {
    double most = 0.0;
    for (const PlacedShape& s : shapes_) {
      for (const Vec3& c : s.corners) most = std::max(most, (a[s.link] * c - b[s.link] * c).norm());
    }
    return most;
  }

  // The link whose shape overlaps the volume at joints 'q' ("" for none).
  std::string hit(const std::vector<Eigen::Isometry3d>& link_poses) {
    if (!tree_) return "";
    fcl::CollisionRequestd request;
    for (PlacedShape& s : shapes_) {
      s.object->setTransform(link_poses[s.link] * s.origin);
      s.object->computeAABB();
      const fcl::AABBd& box = s.object->getAABB();
      // The octree's box is its whole key space: cull by the material's own bounds.
      if ((box.min_.array() > hi_.array()).any() || (box.max_.array() < lo_.array()).any()) continue;
      fcl::CollisionResultd result;
      if (fcl::collide(s.object.get(), tree_.get(), request, result) > 0 || result.isCollision()) {
        return arm_.chain_links()[s.link];
      }
    }
    return "";
  }

 private:
  const ArmModel& arm_;
  Eigen::Isometry3d bed_from_base_;
  const ArmCollisionOptions& options_;
  PrintedVolume volume_;
  std::vector<PlacedShape> shapes_;
  std::vector<Bead> pending_;
  std::unique_ptr<fcl::CollisionObjectd> tree_;
  Vec3 lo_ = Vec3::Constant(1e18), hi_ = Vec3::Constant(-1e18);
};

}  // namespace

std::optional<ArmCollision> find_arm_collision(const ParsedGcode& gcode, const ArmTrajectory& trajectory,
                                               const ArmModel& arm, const ArmCellOptions& cell,
                                               const ArmCollisionOptions& options) {
  std::map<int, const GcodeMove*> move_of_line;
  for (const GcodeMove& move : gcode.moves) move_of_line[move.line] = &move;
  ArmSweep sweep(arm, cell, options);
  const auto& samples = trajectory.samples;
  double batch_mm = 0.0;
  int layer = -2;
  std::vector<Eigen::Isometry3d> before;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto found = move_of_line.find(samples[k].gcode_line);
    const GcodeMove* move = found == move_of_line.end() ? nullptr : found->second;
    if (move && move->layer != layer) {
      sweep.flush();
      layer = move->layer;
    }
    if (batch_mm >= options.batch_path_mm) {
      sweep.flush();
      batch_mm = 0.0;
    }
    const std::vector<Eigen::Isometry3d> now = sweep.poses(samples[k].q);
    // The step from the point before: checked at in-between joints where the links move far.
    const int parts = k == 0 ? 1
                             : std::max(1, static_cast<int>(std::ceil(sweep.travel(before, now) /
                                                                       options.max_shape_travel_mm)));
    for (int i = 1; i <= parts; ++i) {
      const std::vector<Eigen::Isometry3d> at =
          i == parts ? now : sweep.poses(samples[k - 1].q + (samples[k].q - samples[k - 1].q) * (double(i) / parts));
      const std::string link = sweep.hit(at);
      if (!link.empty()) return ArmCollision{link, samples[k].gcode_line, k, samples[k].tip_mm};
    }
    before = now;
    if (k > 0 && move && move->is_extrusion && samples[k].filament_mm > samples[k - 1].filament_mm) {
      sweep.add({samples[k - 1].tip_mm, samples[k].tip_mm, move->width_mm > 0.0 ? move->width_mm : 0.45});
      batch_mm += (samples[k].tip_mm - samples[k - 1].tip_mm).norm();
    }
  }
  return std::nullopt;
}

void refuse_arm_collisions(const ParsedGcode& gcode, const ArmTrajectory& trajectory, const ArmModel& arm,
                           const ArmCellOptions& cell, const ArmCollisionOptions& options) {
  const std::optional<ArmCollision> hit = find_arm_collision(gcode, trajectory, arm, cell, options);
  if (!hit) return;
  char point[96];
  std::snprintf(point, sizeof point, "(%.3f, %.3f, %.3f) mm", hit->tip_mm.x(), hit->tip_mm.y(), hit->tip_mm.z());
  throw InputError("arm trajectory: G-code line " + std::to_string(hit->gcode_line) + ", point " + point +
                   " (print_bed frame): the arm's link '" + hit->link +
                   "' runs into material printed before; place the part elsewhere on the bed or the bed "
                   "elsewhere in the cell");
}

}  // namespace nps
