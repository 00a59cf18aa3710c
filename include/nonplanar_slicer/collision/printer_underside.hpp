// The URDF printhead as an underside: every link's lowest point per offset from the nozzle tip.
#pragma once

#include <memory>
#include <vector>

#include "nonplanar_slicer/collision/printer_model.hpp"
#include "nonplanar_slicer/geometry/head_underside.hpp"

namespace fcl {
template <typename S>
class CollisionObject;
}  // namespace fcl

namespace nps {

// The links of 'printer' with collision geometry, placed with the tip at the origin, that can
// meet material: their shapes are read (mesh files, FCL geometry) once, for the head's radius
// and then for its underside.
//
// On a Cartesian printer the head follows the tip; gantry rods follow it in some axes only, and
// are long enough that where along them the tip stands does not change what lies under them
// near the print, so 'tip_mm' is best the print's middle. Each shape is taken 'clearance_mm'
// lower than it is, for a margin, except those reaching down to within 'clearance_mm' of the
// tip (the nozzle, which prints and has the tip zone). Shapes whose lowest point is more than
// 'max_height_mm' above the tip are left out: no material reaches them (a part's height, for
// the print of that part).
class LowPrinterShapes {
 public:
  LowPrinterShapes(const PrinterModel& printer, const Vec3& tip_mm, double clearance_mm,
                   double max_height_mm = HeadUnderside::kNone);
  ~LowPrinterShapes();
  LowPrinterShapes(const LowPrinterShapes&) = delete;
  LowPrinterShapes& operator=(const LowPrinterShapes&) = delete;

  // How far from the tip, horizontally, the shapes reach (0 when there are none).
  double reach_mm() const;
  // The offsets (cells of 'cell_mm' centred on its multiples) under the shapes' boxes.
  OffsetBox offset_box(double cell_mm) const;
  // Adds every shape to 'head', one part per shape, named after its link.
  void add_to(HeadUnderside& head) const;

 private:
  struct Shape {
    const PrinterLink* link;
    std::unique_ptr<fcl::CollisionObject<double>> object;
  };
  double clearance_mm_;
  std::vector<Shape> shapes_;
};

}  // namespace nps
