// The URDF printhead's links, rasterised into the head's underside.
#include "nonplanar_slicer/collision/printer_underside.hpp"

#include <algorithm>
#include <memory>

#include "nonplanar_slicer/collision/fcl_geometry.hpp"
#include "shape_underside.hpp"

namespace nps {

namespace {

// Calls 'visit(link, placed object)' for every collision shape of 'printer' with the tip at the
// origin whose lowest point, taken 'clearance_mm' lower, is at most 'max_height_mm' high.
template <typename Visit>
void for_each_low_shape(const PrinterModel& printer, const Vec3& tip_mm, double clearance_mm, double max_height_mm,
                        Visit visit) {
  const std::vector<Eigen::Isometry3d> poses = printer.link_poses(tip_mm);
  const Eigen::Isometry3d to_tip(Eigen::Translation3d(-tip_mm));
  for (std::size_t l = 0; l < printer.links().size(); ++l) {
    const PrinterLink& link = printer.links()[l];
    for (const CollisionShape& shape : link.shapes) {
      fcl::CollisionObjectd object(to_fcl_geometry(shape));
      object.setTransform(to_tip * poses[l] * shape.origin);
      if (placed_box(object).min_.z() - clearance_mm > max_height_mm) continue;
      visit(link, object);
    }
  }
}

}  // namespace

void add_printer_links(HeadUnderside& head, const PrinterModel& printer, const Vec3& tip_mm, double clearance_mm,
                       double max_height_mm) {
  const double cell = head.cell_mm();
  // Offset cells are centred on multiples of the cell size.
  const Vec2 min_xy = Vec2::Constant(-(head.radius_cells() + 0.5) * cell);
  for_each_low_shape(printer, tip_mm, clearance_mm, max_height_mm,
                     [&](const PrinterLink& link, const fcl::CollisionObjectd& object) {
                       CellPatch patch = lowest_over_cells(object, min_xy, cell, head.side(), head.side());
                       if (placed_box(object).min_.z() > clearance_mm) {
                         for (double& z : patch.lowest) z -= clearance_mm;
                         for (double& z : patch.at_centre) z -= clearance_mm;
                       }
                       head.add_part("link '" + link.name + "'", patch.c0, patch.r0, patch.columns, patch.rows,
                                     patch.lowest, patch.at_centre);
                     });
}

double printer_links_reach_mm(const PrinterModel& printer, const Vec3& tip_mm, double clearance_mm,
                              double max_height_mm) {
  double reach = 0.0;
  for_each_low_shape(printer, tip_mm, clearance_mm, max_height_mm,
                     [&](const PrinterLink&, const fcl::CollisionObjectd& object) {
                       const fcl::AABBd box = placed_box(object);
                       const Vec2 far = box.min_.head<2>().cwiseAbs().cwiseMax(box.max_.head<2>().cwiseAbs());
                       reach = std::max(reach, far.norm());
                     });
  return reach;
}

}  // namespace nps
