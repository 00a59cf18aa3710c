// What the independent checker needs to know about the printer: the head's cone, the layer plan and the surface rules.
#pragma once

#include <memory>
#include <string>

#include "nonplanar_slicer/config/print_config.hpp"

namespace nps::check {

class HeadUnderside;

// The head as the cone of the options: material at height dz above the tip and horizontal
// distance r is hit when min(dz, height_mm) > r * tan(angle_deg) (columns are solid from below,
// so a wall taller than the cone is hit where its part below the cone top is inside). The
// nozzle's own zone does not count: material no higher than 'tip_clearance_mm' above the tip
// within 'tip_radius_mm' of it.
struct Cone {
  double angle_deg = 45.0;  // from the horizontal
  double height_mm = 7.5;
  double tip_clearance_mm = 0.3;
  double tip_radius_mm = 0.8;
};

// Planar layer j (0-based) has its top at first_layer_height_mm + j * layer_height_mm.
struct LayerPlan {
  double first_layer_height_mm = 0.3;
  double layer_height_mm = 0.2;
  double top_of(int layer) const { return first_layer_height_mm + layer * layer_height_mm; }
  double height_of(int layer) const { return layer == 0 ? first_layer_height_mm : layer_height_mm; }
  // The highest layer whose top is <= 'z' (+1e-9), -1 when even the first one is above.
  int highest_layer_at_or_below(double z) const;
};

// Which upward areas are candidates for nonplanar top shells (README "Nonplanar top layers").
struct SurfaceRules {
  double max_angle_deg = 20.0;
  double max_height_mm = 10.0;
  double min_area_mm2 = 20.0;
  double flat_below_mm = 0.01;  // flatter surfaces print exactly planar
};

struct CheckOptions {
  Cone cone;
  // What of the head judges every move: the cone (collision_model cone or both) and the URDF's
  // links (urdf or both; 'head' null: none). Either way the cone's tip zone is the bead laid.
  bool cone_judges = true;
  std::shared_ptr<const HeadUnderside> head;
  LayerPlan layers;
  SurfaceRules surfaces;
  double cell_mm = 0.1;              // height field of deposited material
  double sample_step_mm = 0.1;       // cone test along every move
  double default_width_mm = 0.45;    // bead width until a ;WIDTH: comment says otherwise
  double reach_grid_mm = 0.2;        // grid of surface points the brute-force reachability tests
  double min_penetration_mm = 1e-3;  // deeper contacts are collisions (float noise stays below)
  // A URDF link's contact counts only deeper than this: the link underside's 0.05 mm cells hold
  // the lowest point over the whole cell, which on the nozzle's 43 degree flank reads up to
  // 0.065 mm low, so shallower contacts cannot be told from none.
  double link_tolerance_mm = 0.1;
  double kept_margin_mm = 0.15;      // a depth-0 bead keeps the area this far beyond its half width
};

// Where the checker looks for urdf/ and config/: $NPS_SHARE_DIR, else the source tree it was built from.
std::string checker_package_dir();

// The options 'config' prints with (cone, head underside of printhead_urdf, tip zone, layers,
// surface rules, line width). printhead_urdf is absolute or relative to 'package_dir'.
CheckOptions options_from(const PrintConfig& config, const std::string& package_dir = checker_package_dir());

}  // namespace nps::check
