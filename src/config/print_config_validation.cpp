// validate(): every option within its range, and the combinations a printer can actually print.
#include <algorithm>
#include <cmath>
#include <string>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/config/option_table.hpp"
#include "nonplanar_slicer/config/print_config.hpp"

namespace nps {

namespace {

const char* kSource = "config";

// Configs built in code never went through the profile reader, so ranges are checked again.
void check_ranges(const PrintConfig& config) {
  for (const OptionSpec& spec : option_table()) {
    std::visit(
        [&](auto member) {
          using Value = std::decay_t<decltype(config.*member)>;
          auto check = [&](double value) {
            if (!(value >= spec.min && value <= spec.max)) {
              const std::string unit = option_unit(spec.key);
              throw InputError(std::string(kSource) + ": " + spec.key + " = " +
                               *format_option(config, spec.key) + " is out of range; allowed " +
                               format_number(spec.min) + ".." + format_number(spec.max) +
                               (unit.empty() ? "" : " " + unit));
            }
          };
          if constexpr (std::is_same_v<Value, double> || std::is_same_v<Value, int> ||
                        std::is_same_v<Value, long>) {
            check(static_cast<double>(config.*member));
          } else if constexpr (std::is_same_v<Value, std::array<double, 2>> ||
                               std::is_same_v<Value, std::array<double, 3>>) {
            for (double value : config.*member) check(value);
          }
        },
        spec.member);
  }
}

std::string mm(double value) { return format_number(value, 4) + " mm"; }

void check_layer_height(const char* key, double height, double nozzle) {
  const double limit = 0.8 * nozzle;
  if (height > limit + 1e-9) {
    throw InputError(std::string(kSource) + ": " + key + " = " + mm(height) +
                     " is too thick for nozzle_diameter_mm = " + mm(nozzle) +
                     "; allowed at most " + mm(limit) + " (0.8 x nozzle)");
  }
}

void check_width(const char* key, double width, double nozzle, double layer_height) {
  const double low = 0.6 * nozzle;
  const double high = 3.0 * nozzle;
  if (width < low - 1e-9 || width > high + 1e-9) {
    throw InputError(std::string(kSource) + ": " + key + " = " + mm(width) +
                     " does not fit nozzle_diameter_mm = " + mm(nozzle) + "; allowed " +
                     format_number(low, 4) + ".." + format_number(high, 4) +
                     " mm (0.6..3 x nozzle)");
  }
  // The flow model is a rectangle with round ends; a line narrower than it is high is a blob.
  if (width < layer_height) {
    throw InputError(std::string(kSource) + ": " + key + " = " + mm(width) +
                     " is narrower than the layer it fills (" + mm(layer_height) +
                     "); allowed at least the layer height");
  }
}

}  // namespace

void validate(const PrintConfig& config) {
  check_ranges(config);
  if (config.nonplanar_layers && config.collision_model != CollisionModel::Cone && config.printhead_urdf.empty()) {
    throw InputError("collision_model = " + enum_names<CollisionModel>().at(static_cast<std::size_t>(config.collision_model)) +
                     " needs the printhead's URDF, but printhead_urdf is empty; name one (e.g. urdf/ultimaker2.urdf) "
                     "or set collision_model: cone");
  }
  const double nozzle = config.nozzle_diameter_mm;
  check_layer_height("layer_height_mm", config.layer_height_mm, nozzle);
  check_layer_height("first_layer_height_mm", config.first_layer_height_mm, nozzle);
  check_width("extrusion_width_mm", config.extrusion_width_mm, nozzle, config.layer_height_mm);
  if (config.first_layer_extrusion_width_mm > 0.0) {
    check_width("first_layer_extrusion_width_mm", config.first_layer_extrusion_width_mm, nozzle,
                config.first_layer_height_mm);
  }
  if (config.perimeters == 0 && config.infill_density_percent == 0.0 &&
      config.top_solid_layers == 0 && config.bottom_solid_layers == 0) {
    throw InputError(std::string(kSource) +
                     ": nothing to print: perimeters, infill_density_percent, top_solid_layers "
                     "and bottom_solid_layers are all 0; set at least one above 0");
  }
  // Solid shells with nothing between them: the top shells would be laid on air.
  if (config.perimeters == 0 && config.infill_density_percent == 0.0) {
    throw InputError(std::string(kSource) +
                     ": perimeters = 0 and infill_density_percent = 0 leave every layer between the "
                     "solid shells empty, so the top shells would be printed on air; set perimeters "
                     "or infill_density_percent above 0");
  }
  if (config.first_layer_height_mm > config.max_print_height_mm) {
    throw InputError(std::string(kSource) + ": first_layer_height_mm = " +
                     mm(config.first_layer_height_mm) + " is above max_print_height_mm = " +
                     mm(config.max_print_height_mm));
  }
  if (config.filament_diameter_mm < nozzle) {
    throw InputError(std::string(kSource) + ": filament_diameter_mm = " +
                     mm(config.filament_diameter_mm) + " is thinner than nozzle_diameter_mm = " +
                     mm(nozzle) + "; allowed at least the nozzle diameter");
  }
  if (config.retract_length_mm > 0.0 &&
      config.retract_speed_mm_s > config.machine_max_feedrate_e_mm_s) {
    throw InputError(std::string(kSource) + ": retract_speed_mm_s = " +
                     format_number(config.retract_speed_mm_s) +
                     " mm/s is faster than machine_max_feedrate_e_mm_s = " +
                     format_number(config.machine_max_feedrate_e_mm_s) +
                     " mm/s; allowed at most the extruder's limit");
  }
  if (config.max_fan_speed_percent < config.fan_speed_percent) {
    throw InputError(std::string(kSource) + ": max_fan_speed_percent = " +
                     std::to_string(config.max_fan_speed_percent) + " is below fan_speed_percent = " +
                     std::to_string(config.fan_speed_percent) +
                     "; the fan of short layers must be at least the normal fan (allowed " +
                     std::to_string(config.fan_speed_percent) + "..100)");
  }
  if (config.machine_acceleration_mm_s2 >
      std::max(config.machine_max_acceleration_x_mm_s2, config.machine_max_acceleration_y_mm_s2)) {
    throw InputError(std::string(kSource) + ": machine_acceleration_mm_s2 = " +
                     format_number(config.machine_acceleration_mm_s2) +
                     " mm/s^2 is above the X and Y limits (machine_max_acceleration_x_mm_s2, "
                     "machine_max_acceleration_y_mm_s2)");
  }
}

}  // namespace nps
