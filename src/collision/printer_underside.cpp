// The URDF printhead's links, rasterised into the head's underside.
#include "nonplanar_slicer/collision/printer_underside.hpp"

#include <algorithm>
#include <cmath>

#include "nonplanar_slicer/collision/fcl_geometry.hpp"
#include "shape_underside.hpp"

namespace nps {

LowPrinterShapes::LowPrinterShapes(const PrinterModel& printer, const Vec3& tip_mm, double clearance_mm,
                                   double max_height_mm)
    : clearance_mm_(clearance_mm) {
  const std::vector<Eigen::Isometry3d> poses = printer.link_poses(tip_mm);
  const Eigen::Isometry3d to_tip(Eigen::Translation3d(-tip_mm));
  for (std::size_t l = 0; l < printer.links().size(); ++l) {
    const PrinterLink& link = printer.links()[l];
    for (const CollisionShape& shape : link.shapes) {
      auto object = std::make_unique<fcl::CollisionObjectd>(to_fcl_geometry(shape));
      object->setTransform(to_tip * poses[l] * shape.origin);
      if (placed_box(*object).min_.z() - clearance_mm > max_height_mm) continue;
      shapes_.push_back({&link, std::move(object)});
    }
  }
}

LowPrinterShapes::~LowPrinterShapes() = default;

double LowPrinterShapes::reach_mm() const {
  double reach = 0.0;
  for (const Shape& shape : shapes_) {
    const fcl::AABBd box = placed_box(*shape.object);
    const Vec2 far = box.min_.head<2>().cwiseAbs().cwiseMax(box.max_.head<2>().cwiseAbs());
    reach = std::max(reach, far.norm());
  }
  return reach;
}

OffsetBox LowPrinterShapes::offset_box(double cell_mm) const {
  // Offset cells are centred on multiples of the cell size; a cell more each way, so that no
  // rounding at a box's edge leaves a cell of a shape outside.
  const auto offset = [&](double mm) { return static_cast<int>(std::floor(mm / cell_mm + 0.5)); };
  OffsetBox box;
  for (const Shape& shape : shapes_) {
    const fcl::AABBd placed = placed_box(*shape.object);
    box = box.united({offset(placed.min_.x()) - 1, offset(placed.max_.x()) + 1, offset(placed.min_.y()) - 1,
                      offset(placed.max_.y()) + 1});
  }
  return box;
}

void LowPrinterShapes::add_to(HeadUnderside& head) const {
  const double cell = head.cell_mm();
  const OffsetBox& box = head.box();
  // Offset cells are centred on multiples of the cell size.
  const Vec2 min_xy = (Vec2(box.x0, box.y0) - Vec2::Constant(0.5)) * cell;
  for (const Shape& shape : shapes_) {
    CellPatch patch = lowest_over_cells(*shape.object, min_xy, cell, box.columns(), box.rows());
    if (placed_box(*shape.object).min_.z() > clearance_mm_) {
      for (double& z : patch.lowest) z -= clearance_mm_;
      for (double& z : patch.at_centre) z -= clearance_mm_;
    }
    head.add_part("link '" + shape.link->name + "'", box.x0 + patch.c0, box.y0 + patch.r0, patch.columns, patch.rows, patch.lowest,
                  patch.at_centre);
  }
}

}  // namespace nps
