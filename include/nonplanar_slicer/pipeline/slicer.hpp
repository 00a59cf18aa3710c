// The slicing pipeline: the one place that knows the order of the stages.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "nonplanar_slicer/collision/head_collision_check.hpp"
#include "nonplanar_slicer/collision/printer_model.hpp"
#include "nonplanar_slicer/common/deadline.hpp"
#include "nonplanar_slicer/common/progress.hpp"
#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/gcode/gcode_generator.hpp"
#include "nonplanar_slicer/geometry/head_underside.hpp"
#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "nonplanar_slicer/nonplanar/nonplanar_surface.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"
#include "nonplanar_slicer/slicing/overhangs.hpp"
#include "nonplanar_slicer/slicing/slice_mesh.hpp"
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"

namespace nps {

// The stages in order, as a table of contents of the pipeline.
enum class SliceStep {
  Place,        // scale, rotate, set the part on the bed; check it fits
  Slice,        // cut the mesh into ExPolygons per layer
  Nonplanar,    // find surfaces, check the head against the part, make room in the stack
  Perimeters,   // walls and gap fill per island
  Classify,     // top / bottom / internal solid / sparse
  Fill,         // infill and skins per surface type
  Order,        // print order, seams, simplification; nonplanar shells projected
  HeadReview,   // the URDF head against the printed volume; cut surfaces go back to Nonplanar
  Gcode,        // moves, retractions, estimates
};

struct SliceResult {
  MeshReport mesh_report;
  SliceReport slice_report;
  BoundingBox3 part_bounds;  // after placement
  std::vector<Layer> layers;
  std::vector<ExPolygons> slices;  // per layer, planar part only, for tests and markers
  std::vector<NonplanarSurface> surfaces;  // every candidate with its verdict (facets dropped)
  std::vector<LayerToolpaths> toolpaths;
  // What the FCL review of the toolpaths found (it runs when the printed volume is wanted).
  std::vector<HeadCollision> head_collisions;
  int reachability_passes = 0;  // walks of the reachability check until nothing more was cut
  // The head the reachability check asked; the G-code's travels clear it too (null: none).
  std::shared_ptr<const HeadUnderside> head;
  // The printed volume the head review saw, coarsened (empty unless keep_printed_volume()).
  PrintedVolumeCubes printed_volume;
  GcodeStats gcode;
  double slicing_time_s = 0.0;
  std::vector<std::string> notes;  // what the user should know (repairs, ...)
  // What overhangs beyond support_threshold_deg (whether or not support prints under it).
  OverhangSummary overhangs;
};

// Places 'mesh' on the bed by the placement options of 'config' (scale, rotation, centre or
// translation), as Slicer::plan does.
void place_part(TriangleMesh& mesh, const PrintConfig& config);

// What keeps a placed part of bounds 'b' from printing on the bed of 'config': 'off_bed' with
// "spans x .. mm, y .. mm, outside the bed (bed_size_mm = W x H)", or "is .. mm tall, above
// max_print_height_mm = .."; an empty text when it fits. Callers add whose part and the advice.
struct BedFit {
  bool off_bed = false;
  std::string problem;
};
BedFit check_bed_fit(const BoundingBox3& b, const PrintConfig& config);

// Where the package's files (config/, urdf/) are: $NPS_SHARE_DIR, else the source tree built.
std::string default_package_dir();
// The printhead URDF 'config' names, as a path: absolute ones as they are, others below
// 'package_dir'.
std::string printhead_urdf_path(const PrintConfig& config, const std::string& package_dir);

class Slicer {
 public:
  // Validates 'config' and loads its printhead URDF when the collision model needs it
  // (InputError when either is impossible). Relative URDF paths are taken from 'package_dir'.
  explicit Slicer(PrintConfig config, const std::string& package_dir = default_package_dir());

  // Places 'mesh' and plans its toolpaths (all stages but G-code).
  SliceResult plan(TriangleMesh mesh, const ProgressCallback& progress = {}) const;

  // Judges with 'printer' instead of the config's printhead_urdf (a URDF that came as text,
  // such as ROS's robot_description). No effect when the cone alone judges.
  void use_printer(std::shared_ptr<const PrinterModel> printer);
  // The printhead the URDF check uses (null when the cone alone judges).
  const std::shared_ptr<const PrinterModel>& printer() const { return printer_; }
  // Keeps the head review's printed volume in SliceResult::printed_volume as cubes of about
  // 'cube_mm' (for display; 0: not kept, the default).
  void keep_printed_volume(double cube_mm) { volume_cube_mm_ = cube_mm; }
  // Writes the printed volume of the head review to 'path' (.bt, for octovis) on each plan.
  void save_printed_volume(const std::string& path) { save_volume_bt_ = path; }

  // Writes the G-code of 'result' to 'gcode_path' (through a temporary file, renamed at the
  // end, so no half-written file is left behind) and fills result.gcode.
  void write_gcode(SliceResult& result, const std::string& gcode_path,
                   const ProgressCallback& progress = {}) const;

  // Writes the G-code of 'result' to 'out' and fills result.gcode.
  void write_gcode(SliceResult& result, std::ostream& out, const ProgressCallback& progress = {}) const;

  const PrintConfig& config() const { return config_; }

 private:
  SliceResult plan_once(const TriangleMesh& mesh, const ProgressCallback& progress, const Deadline& deadline) const;


  PrintConfig config_;
  std::shared_ptr<const PrinterModel> printer_;  // null when the cone alone judges
  std::string save_volume_bt_;
  double volume_cube_mm_ = 0.0;
};

// Reads 'mesh_path', slices it with 'config' and writes 'gcode_path': what the CLI and the
// ROS node do. InputError for bad input; nothing is written then.
// 'volume_bt_path', when set, receives the printed volume of the head review (octovis).
SliceResult slice_file(const std::string& mesh_path, const PrintConfig& config,
                       const std::string& gcode_path, const ProgressCallback& progress = {},
                       const std::string& package_dir = default_package_dir(),
                       const std::string& volume_bt_path = "");
// The same with a slicer the caller set up (its config's mesh limits apply).
SliceResult slice_file(const std::string& mesh_path, const Slicer& slicer, const std::string& gcode_path,
                       const ProgressCallback& progress = {});

}  // namespace nps
