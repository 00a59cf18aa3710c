// Sequential printing: several parts one after the other, each finished before the next starts.
#pragma once

#include <string>
#include <vector>

#include "nonplanar_slicer/collision/printer_model.hpp"
#include "nonplanar_slicer/common/progress.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"

namespace nps {

// Plans every part of 'placed' (meshes already where they print; 'names' for errors) alone with
// 'slicer', in order, and joins the plans: the layers of the second part follow the last layer
// of the first, and so on (only the first part has a skirt). Surface ids are renumbered so they
// stay unique. Then 'printer' (the URDF printhead and gantry) is placed along the outer
// perimeters of each part after the first, at layers at most 'check_every_mm' apart in height,
// and along all its nonplanar shells, and tested against the parts printed before it; a hit is
// an InputError naming both parts, the link, the point and the height.
SliceResult plan_sequential(const std::vector<TriangleMesh>& placed, const std::vector<std::string>& names,
                            const Slicer& slicer, const PrinterModel& printer, const ProgressCallback& progress = {},
                            double check_every_mm = 1.0);

// The room a sequential print needs between parts arranged in print order, later parts to +x
// in a row and later rows to +y: how far the head and gantry of 'printer' reach from the tip
// toward -x and -y (so over the parts printed before) with some part of them lower than
// 'earlier_height_mm' above the tip, plus a voxel of margin, and at least part_spacing_mm. A
// gantry rod along x below that height (it spans the bed wherever the tip is) makes the x gap
// wider than the bed: one part per row.
struct SequentialGaps {
  double x_mm = 0.0, y_mm = 0.0;
};
SequentialGaps sequential_gaps(const PrinterModel& printer, const PrintConfig& config, double earlier_height_mm);

}  // namespace nps
