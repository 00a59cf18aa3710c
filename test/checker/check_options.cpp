// Reads the checker's options out of a PrintConfig, so tests and the CLI judge what the slicer was asked to do.
#include "checker/check_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "checker/head_underside.hpp"
#include "checker/urdf_head.hpp"

namespace nps::check {

int LayerPlan::highest_layer_at_or_below(double z) const {
  if (z + 1e-9 < first_layer_height_mm) return -1;
  return static_cast<int>(std::floor((z - first_layer_height_mm) / layer_height_mm + 1e-9));
}

std::string checker_package_dir() {
  if (const char* dir = std::getenv("NPS_SHARE_DIR")) return dir;
  return NPS_CHECK_PACKAGE_DIR;
}

CheckOptions options_from(const PrintConfig& config, const std::string& package_dir) {
  CheckOptions o;
  // The slicer's rule (README, "printers are plain URDF"): an absolute path as it is, else under the package.
  const std::string& urdf = config.printhead_urdf;
  if (config.collision_model != CollisionModel::Cone && !urdf.empty()) {
    const std::string path = urdf[0] == '/' ? urdf : package_dir + "/" + urdf;
    o.head = std::make_shared<const HeadUnderside>(HeadUnderside::from_model(read_urdf_head(path, package_dir)));
  }
  // Without a URDF the cone is all the checker knows of the head, whatever the model says.
  o.cone_judges = config.collision_model != CollisionModel::Urdf || !o.head;
  o.cone.angle_deg = config.printhead_cone_angle_deg;
  o.cone.height_mm = config.printhead_cone_height_mm;
  o.cone.tip_clearance_mm = config.collision_tip_clearance_mm;
  // The tip zone (README "tip zone"): twice the nozzle diameter, and for a cone flatter than
  // that, out to where the cone reaches the clearance height.
  o.cone.tip_radius_mm = std::max(2.0 * config.nozzle_diameter_mm,
                                  config.collision_tip_clearance_mm / std::tan(config.printhead_cone_angle_deg * M_PI / 180.0));
  o.layers.first_layer_height_mm = config.first_layer_height_mm;
  o.layers.layer_height_mm = config.layer_height_mm;
  o.surfaces.max_angle_deg = config.nonplanar_max_angle_deg;
  o.surfaces.max_height_mm = config.nonplanar_max_height_mm;
  o.surfaces.min_area_mm2 = config.nonplanar_min_area_mm2;
  o.default_width_mm = config.extrusion_width_mm;
  return o;
}

}  // namespace nps::check
