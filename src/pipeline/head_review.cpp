// The printhead as the pipeline asks it: underside, FCL review options, collisions in words.
#include "nonplanar_slicer/pipeline/head_review.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nonplanar_slicer/collision/printer_underside.hpp"

namespace nps {

HeadCheckOptions head_check_options(const PrintConfig& config) {
  HeadCheckOptions options;
  options.voxel_mm = config.collision_voxel_mm;
  options.sample_spacing_mm = config.collision_sample_spacing_mm;
  // The tip's flat face is about twice the orifice. Voxels round material up by as much as
  // their size, so the zone is one voxel larger each way: the bead just printed beside the
  // tip must not count as a hit because its voxel sticks out.
  options.tip_clearance_height_mm = config.collision_tip_clearance_mm + config.collision_voxel_mm;
  options.tip_clearance_radius_mm = config.nozzle_diameter_mm * 2.0 + config.collision_voxel_mm;
  return options;
}

std::string describe(const HeadCollision& c) {
  char text[256];
  std::snprintf(text, sizeof text, "link '%s' hits printed material at (%.2f, %.2f, %.2f) in layer %d%s",
                c.link.c_str(), c.contact_mm.x(), c.contact_mm.y(), c.contact_mm.z(), c.layer + 1,
                c.during_travel ? " while travelling" : "");
  return text;
}

std::unique_ptr<HeadUnderside> make_head_underside(const PrintConfig& config, const PrinterModel* printer,
                                                   const BoundingBox3& part) {
  const double cell = config.collision_voxel_mm;
  const Vec3 size = part.size();
  // Material never stands higher above the tip than the part is tall: head parts above that
  // are left out, and the offsets they alone would need.
  const double max_height = size.z() + cell;
  const bool cone = config.collision_model != CollisionModel::Urdf;
  const bool links = config.collision_model != CollisionModel::Cone && printer;
  const Vec3 tip = 0.5 * (part.min + part.max);
  const double cone_slope = std::tan(config.printhead_cone_angle_deg * M_PI / 180.0);
  double reach = 0.0;
  if (cone) reach = std::min(config.printhead_cone_height_mm, max_height) / cone_slope;
  // A voxel lower: the FCL review of the toolpaths rounds the printed beads up to its voxels,
  // and should agree.
  std::unique_ptr<LowPrinterShapes> link_shapes;
  if (links) {
    link_shapes = std::make_unique<LowPrinterShapes>(*printer, tip, config.collision_voxel_mm, max_height);
    reach = std::max(reach, link_shapes->reach_mm());
  }
  // No offset longer than the part's diagonal can join two points of it.
  const double diagonal = std::hypot(size.x(), size.y());
  const int radius = static_cast<int>(std::ceil(std::min(reach, diagonal) / cell)) + 2;
  OffsetBox box;
  if (cone)
    box = cone_box(cell, config.printhead_cone_angle_deg, std::min(config.printhead_cone_height_mm, max_height));
  if (link_shapes) box = box.united(link_shapes->offset_box(cell));
  auto head = std::make_unique<HeadUnderside>(cell, box, OffsetBox::square(radius));
  double tip_radius = 2.0 * config.nozzle_diameter_mm;
  const double tip_height = config.collision_tip_clearance_mm;
  if (cone) {
    add_cone(*head, config.printhead_cone_angle_deg, std::min(config.printhead_cone_height_mm, max_height));
    tip_radius = std::max(tip_radius, tip_height / cone_slope);
  }
  if (link_shapes) link_shapes->add_to(*head);
  head->set_tip_zone(tip_radius, tip_height);
  return head;
}

}  // namespace nps
