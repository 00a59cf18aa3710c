// The printhead as the pipeline asks it: the underside the reachability check tests, the
// options of the FCL review, and collisions in words.
#pragma once

#include <memory>
#include <string>

#include "nonplanar_slicer/collision/head_collision_check.hpp"
#include "nonplanar_slicer/collision/printer_model.hpp"
#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/geometry/head_underside.hpp"

namespace nps {

HeadCheckOptions head_check_options(const PrintConfig& config);

// The head of 'config's collision_model (the cone, the links of 'printer', or both) seen from
// below, on cells of collision_voxel_mm and offsets reaching across 'part', with the tip zone
// (collision_tip_clearance_mm within twice the nozzle diameter; for a cone flatter than that
// zone's own slope, out to where the cone reaches the zone's height).
std::unique_ptr<HeadUnderside> make_head_underside(const PrintConfig& config, const PrinterModel* printer,
                                                   const BoundingBox3& part);

// "link 'fan_shroud' hits printed material at (x, y, z) in layer n (while travelling)".
std::string describe(const HeadCollision& collision);

}  // namespace nps
