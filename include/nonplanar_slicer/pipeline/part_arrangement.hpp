// Several parts in one job: each placed as asked or arranged, checked, merged into one mesh.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "nonplanar_slicer/common/progress.hpp"
#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "nonplanar_slicer/pipeline/sequential_print.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"

namespace nps {

// One part of a job.
struct JobPart {
  std::string name;        // the file, or "part 2": names the part in errors
  TriangleMesh mesh;       // as read (unplaced)
  Placement placement;     // center_on_bed: arranged with the other such parts
  MeshReport mesh_report;  // what reading it found
};

// The placement options of 'config' (scale, rotation_deg, translation_mm, center_on_bed).
Placement part_placement(const PrintConfig& config);

// Where each part went, in the order given.
struct ArrangedParts {
  TriangleMesh mesh;                 // every part where it prints, as one mesh
  std::vector<BoundingBox3> bounds;  // per part, after placement
  std::vector<TriangleMesh> placed;  // per part, where it prints
  std::vector<std::string> names;
};

// Places every part: those with center_on_bed are arranged left to right in rows,
// part_spacing_mm apart, and the group is centred on the bed; the others go where their
// placement says. Throws InputError naming the part when one leaves the bed or is taller than
// max_print_height_mm, and naming both parts, the height and the shared area when two parts'
// cross-sections overlap at some layer.
// With 'gaps_for' (a sequential print) the gaps between arranged parts are those it gives for
// the height of the tallest part printed before the last, instead of part_spacing_mm: the
// parts go in print order, left to right and front (-y) to back, so every part printed before
// another lies to its -x or -y side.
using GapsForHeight = std::function<SequentialGaps(double earlier_height_mm)>;
ArrangedParts arrange_parts(std::vector<JobPart> parts, const PrintConfig& config, const GapsForHeight& gaps_for = {});

// 'config' with the placement that leaves an arranged mesh where it is (no scale, rotation or
// move), for the Slicer that plans it.
PrintConfig config_for_arranged_mesh(PrintConfig config);

// Reads every file of 'mesh_paths' (with the placement of 'placements[i]'), arranges them,
// slices them together layer by layer with 'config' and writes 'gcode_path', as slice_file does
// for one part. InputError for bad input, naming the file; nothing is written then.
SliceResult slice_files(const std::vector<std::string>& mesh_paths, const std::vector<Placement>& placements,
                        const PrintConfig& config, const std::string& gcode_path,
                        const ProgressCallback& progress = {},
                        const std::string& package_dir = default_package_dir(),
                        const std::string& volume_bt_path = "");

// The same for parts already in memory (the ROS node's list of parts), with a slicer whose
// config is config_for_arranged_mesh of 'config'. With sequential_printing the parts are
// printed one after the other (plan_sequential), judged by the slicer's printer or, when it
// has none, the one of printhead_urdf.
SliceResult slice_parts(std::vector<JobPart> parts, const PrintConfig& config, const Slicer& slicer,
                        const std::string& gcode_path, const ProgressCallback& progress = {});

}  // namespace nps
