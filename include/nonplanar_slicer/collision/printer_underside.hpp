// The URDF printhead as an underside: every link's lowest point per offset from the nozzle tip.
#pragma once

#include "nonplanar_slicer/collision/printer_model.hpp"
#include "nonplanar_slicer/geometry/head_underside.hpp"

namespace nps {

// Adds every link of 'printer' with collision geometry to 'head', one part per link (named
// after it), with the tip at 'tip_mm'. On a Cartesian printer the head follows the tip; gantry
// rods follow it in some axes only, and are long enough that where along them the tip stands
// does not change what lies under them near the print, so 'tip_mm' is best the print's middle.
// Each shape is taken 'clearance_mm' lower than it is, for a margin, except those reaching down
// to within 'clearance_mm' of the tip (the nozzle, which prints and has the tip zone). Shapes
// whose lowest point is more than 'max_height_mm' above the tip are left out: no material
// reaches them (a part's height, for the print of that part).
void add_printer_links(HeadUnderside& head, const PrinterModel& printer, const Vec3& tip_mm, double clearance_mm,
                       double max_height_mm = HeadUnderside::kNone);

// How far from the tip, horizontally, the shapes that add_printer_links would add with these
// arguments reach (0 when none).
double printer_links_reach_mm(const PrinterModel& printer, const Vec3& tip_mm, double clearance_mm,
                              double max_height_mm);

}  // namespace nps
