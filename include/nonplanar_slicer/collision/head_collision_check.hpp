// The check of the real printhead (URDF links in FCL) against the printed volume (OctoMap),
// along the nonplanar toolpaths and the travels into them, in print order.
#pragma once

#include <string>
#include <vector>

#include "nonplanar_slicer/collision/printed_volume.hpp"
#include "nonplanar_slicer/collision/printer_model.hpp"
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"

namespace nps {

struct HeadCheckOptions {
  double voxel_mm = 0.25;            // OctoMap resolution
  double sample_spacing_mm = 0.5;    // nozzle positions along each path
  // The nozzle tip touches what it prints: material within this radius of the tip and no higher
  // than 'tip_clearance_height_mm' above it is not a collision.
  double tip_clearance_radius_mm = 0.8;
  double tip_clearance_height_mm = 0.3;
  bool check_travel = true;
  std::string save_volume_bt;  // when set, the printed volume is written there at the end
  // > 0: check_head_collisions returns the printed volume, coarsened to cubes of about this
  // edge (at most 'volume_max_cubes'), for display.
  double volume_cube_mm = 0.0;
  std::size_t volume_max_cubes = 200000;
};

struct HeadCollision {
  int surface_id = -1;  // of the nonplanar path (or of the path a travel goes to)
  int layer = -1;       // 0-based layer index
  std::string link;     // which link of the head hit
  Vec3 tip_mm = Vec3::Zero();      // where the nozzle tip was
  Vec3 contact_mm = Vec3::Zero();  // a point of the material hit
  bool during_travel = false;
  // Every colliding nozzle position of this path and link (tip_mm is the first): what the
  // pipeline cuts out of the surface.
  std::vector<Vec3> all_tips_mm;
};

// Walks 'layers' in print order, adding every extrusion to the printed volume, and tests every
// link of 'printer' at nozzle positions sampled along each nonplanar path (and the travel to
// it) against the material printed before. Planar paths and travels between them are not
// tested: the head is above everything printed then. Returns every collision found (at most
// one per path and link).
// With options.volume_cube_mm > 0, 'volume_cubes' (when not null) receives the printed volume
// the check saw: the material from just below the lowest nonplanar path up (the whole print
// when options.save_volume_bt is set).
std::vector<HeadCollision> check_head_collisions(const std::vector<LayerToolpaths>& layers,
                                                 const PrinterModel& printer,
                                                 const HeadCheckOptions& options,
                                                 PrintedVolumeCubes* volume_cubes = nullptr);

}  // namespace nps
