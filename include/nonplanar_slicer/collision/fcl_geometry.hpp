// The one conversion from a printer's collision shape to FCL geometry.
#pragma once

#include <memory>

#include <fcl/geometry/collision_geometry.h>

#include "nonplanar_slicer/collision/printer_model.hpp"

namespace nps {

// Box, cylinder and sphere become FCL primitives, meshes fcl::BVHModel<fcl::OBBRSSd> (in mm).
// Throws InputError when a mesh file cannot be read.
std::shared_ptr<fcl::CollisionGeometryd> to_fcl_geometry(const CollisionShape& shape);

}  // namespace nps
