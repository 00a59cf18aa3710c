// The arm's links against the material printed before each point of its trajectory (FCL shapes
// against the OctoMap of the printed volume), so a job the arm would plough through is refused.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "nonplanar_slicer/arm/arm_trajectory.hpp"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"

namespace nps {

struct ArmCollisionOptions {
  double voxel_mm = 0.5;           // OctoMap resolution of the printed volume
  double bead_height_mm = 0.3;     // the height of a bead (the G-code names only its width)
  // Between two points the links may move at most this far (any corner of any shape's box);
  // a step that moves them more is checked at joint-space points in between.
  double max_shape_travel_mm = 0.25;
  // Material is added to the volume in batches: at each layer change and after this much
  // filament path. What the current batch prints lies at the tip, where only the links listed
  // in 'unchecked_links' reach (their check is the slicer's head check).
  double batch_path_mm = 200.0;
  // The hotend (heater block and nozzle) touches what it prints; the slicer's nonplanar head
  // check judges it (the tool stays vertical, so it is posed as the slicer's head is).
  std::vector<std::string> unchecked_links = {"hotend"};
};

struct ArmCollision {
  std::string link;
  int gcode_line = 0;
  std::size_t sample = 0;
  Vec3 tip_mm = Vec3::Zero();  // print_bed frame
};

// Walks 'trajectory' (planned for 'gcode' by plan_arm_path) in order, growing the printed volume
// with every extrusion, and returns the first point where a link's collision shape overlaps
// material printed before (nullopt: none).
std::optional<ArmCollision> find_arm_collision(const ParsedGcode& gcode, const ArmTrajectory& trajectory,
                                               const ArmModel& arm, const ArmCellOptions& cell,
                                               const ArmCollisionOptions& options);

// The same; throws InputError naming the link, the G-code line and the point for a collision.
void refuse_arm_collisions(const ParsedGcode& gcode, const ArmTrajectory& trajectory, const ArmModel& arm,
                           const ArmCellOptions& cell, const ArmCollisionOptions& options);

}  // namespace nps
