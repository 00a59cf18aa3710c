// The option table: every PrintConfig member with its key and allowed range, in one place.
#include "nonplanar_slicer/config/option_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace nps {

namespace {

// The key is spelled once, so a profile key can never drift from the member it sets.
#define NPS_OPTION(member, min, max) \
  OptionSpec { #member, &PrintConfig::member, min, max }
#define NPS_TEXT_OPTION(member) \
  OptionSpec { #member, &PrintConfig::member, 0.0, 0.0 }

std::vector<OptionSpec> build_option_table() {
  return {
      // Layers
      NPS_OPTION(layer_height_mm, 0.01, 2.0),
      NPS_OPTION(first_layer_height_mm, 0.01, 2.0),
      // Machine
      NPS_TEXT_OPTION(printer_name),
      NPS_OPTION(nozzle_diameter_mm, 0.05, 3.0),
      NPS_OPTION(filament_diameter_mm, 0.5, 5.0),
      NPS_OPTION(filament_density_g_cm3, 0.1, 25.0),
      NPS_OPTION(bed_size_mm, 10.0, 5000.0),
      NPS_OPTION(max_print_height_mm, 1.0, 5000.0),
      // Extrusion
      NPS_OPTION(extrusion_width_mm, 0.03, 10.0),
      NPS_OPTION(first_layer_extrusion_width_mm, 0.0, 10.0),
      NPS_OPTION(extrusion_multiplier, 0.1, 5.0),
      NPS_OPTION(perimeters, 0, 100),
      NPS_TEXT_OPTION(external_perimeters_first),
      NPS_TEXT_OPTION(gap_fill),
      NPS_OPTION(top_solid_layers, 0, 1000),
      NPS_OPTION(bottom_solid_layers, 0, 1000),
      NPS_OPTION(infill_density_percent, 0.0, 100.0),
      NPS_TEXT_OPTION(infill_pattern),
      NPS_OPTION(infill_angle_deg, -360.0, 360.0),
      NPS_OPTION(infill_overlap_percent, 0.0, 100.0),
      NPS_TEXT_OPTION(seam_position),
      NPS_TEXT_OPTION(ironing),
      NPS_OPTION(ironing_flow_percent, 0.0, 100.0),
      NPS_OPTION(ironing_spacing_mm, 0.01, 2.0),
      NPS_OPTION(ironing_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(resolution_mm, 0.0, 1.0),
      // Skirt and brim
      NPS_OPTION(skirts, 0, 100),
      NPS_OPTION(skirt_distance_mm, 0.0, 1000.0),
      NPS_OPTION(skirt_height_layers, 0, 100000),
      NPS_OPTION(brim_width_mm, 0.0, 200.0),
      // Speeds
      NPS_OPTION(perimeter_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(external_perimeter_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(gap_fill_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(infill_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(solid_infill_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(top_solid_infill_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(skirt_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(first_layer_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(travel_speed_mm_s, 1.0, 2000.0),
      // Retraction
      NPS_OPTION(retract_length_mm, 0.0, 20.0),
      NPS_OPTION(retract_speed_mm_s, 1.0, 500.0),
      NPS_OPTION(retract_lift_mm, 0.0, 20.0),
      NPS_OPTION(retract_before_travel_mm, 0.0, 1000.0),
      // Temperatures and cooling; 0 means "do not heat"
      NPS_OPTION(temperature_c, 0, 450),
      NPS_OPTION(first_layer_temperature_c, 0, 450),
      NPS_OPTION(bed_temperature_c, 0, 150),
      NPS_OPTION(first_layer_bed_temperature_c, 0, 150),
      NPS_OPTION(fan_speed_percent, 0, 100),
      NPS_OPTION(disable_fan_first_layers, 0, 1000000),
      NPS_OPTION(min_layer_time_s, 0.0, 3600.0),
      NPS_OPTION(min_print_speed_mm_s, 0.1, 1000.0),
      NPS_OPTION(max_fan_speed_percent, 0, 100),
      NPS_OPTION(fan_below_layer_time_s, 0.0, 3600.0),
      // G-code
      NPS_TEXT_OPTION(use_relative_e_distances),
      NPS_TEXT_OPTION(start_gcode),
      NPS_TEXT_OPTION(end_gcode),
      // Machine limits
      NPS_OPTION(machine_max_feedrate_x_mm_s, 0.1, 5000.0),
      NPS_OPTION(machine_max_feedrate_y_mm_s, 0.1, 5000.0),
      NPS_OPTION(machine_max_feedrate_z_mm_s, 0.1, 5000.0),
      NPS_OPTION(machine_max_feedrate_e_mm_s, 0.1, 5000.0),
      NPS_OPTION(machine_max_acceleration_x_mm_s2, 1.0, 100000.0),
      NPS_OPTION(machine_max_acceleration_y_mm_s2, 1.0, 100000.0),
      NPS_OPTION(machine_max_acceleration_z_mm_s2, 1.0, 100000.0),
      NPS_OPTION(machine_max_acceleration_e_mm_s2, 1.0, 100000.0),
      NPS_OPTION(machine_acceleration_mm_s2, 1.0, 100000.0),
      NPS_OPTION(machine_max_jerk_xy_mm_s, 0.0, 100.0),
      NPS_OPTION(machine_max_jerk_z_mm_s, 0.0, 100.0),
      NPS_OPTION(machine_max_jerk_e_mm_s, 0.0, 100.0),
      // Support, bridges and overhangs
      NPS_TEXT_OPTION(support),
      NPS_OPTION(support_threshold_deg, 0.0, 89.0),
      NPS_TEXT_OPTION(support_pattern),
      NPS_OPTION(support_spacing_mm, 0.2, 50.0),
      NPS_OPTION(support_z_distance_mm, 0.0, 5.0),
      NPS_OPTION(support_xy_distance_mm, 0.0, 20.0),
      NPS_OPTION(support_interface_layers, 0, 100),
      NPS_OPTION(support_interface_spacing_mm, 0.1, 50.0),
      NPS_OPTION(support_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(support_interface_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(bridge_flow_ratio, 0.1, 3.0),
      NPS_OPTION(bridge_speed_mm_s, 1.0, 1000.0),
      NPS_OPTION(bridge_max_length_mm, 0.0, 1000.0),
      NPS_OPTION(overhang_speed_mm_s, 1.0, 1000.0),
      // Placement of the part
      NPS_OPTION(scale, 0.001, 1000.0),
      NPS_OPTION(rotation_deg, -360.0, 360.0),
      NPS_OPTION(translation_mm, -10000.0, 10000.0),
      NPS_TEXT_OPTION(center_on_bed),
      NPS_OPTION(part_spacing_mm, 0.0, 1000.0),
      NPS_TEXT_OPTION(sequential_printing),
      NPS_TEXT_OPTION(nonplanar_layers),
      NPS_OPTION(nonplanar_max_angle_deg, 0.5, 60.0),
      NPS_OPTION(nonplanar_max_height_mm, 0.1, 100.0),
      NPS_OPTION(nonplanar_min_area_mm2, 0.0, 1e6),
      NPS_OPTION(printhead_cone_angle_deg, 1.0, 89.0),
      NPS_OPTION(printhead_cone_height_mm, 0.5, 500.0),
      NPS_TEXT_OPTION(collision_model),
      NPS_TEXT_OPTION(printhead_urdf),
      NPS_OPTION(collision_voxel_mm, 0.05, 5.0),
      NPS_OPTION(collision_sample_spacing_mm, 0.05, 10.0),
      NPS_OPTION(collision_tip_clearance_mm, 0.0, 5.0),
      // Top surface finish
      NPS_TEXT_OPTION(z_contouring),
      NPS_OPTION(z_contouring_min_z_mm, 0.0, 10000.0),
      NPS_TEXT_OPTION(z_contouring_top_solid_infill),
      NPS_TEXT_OPTION(z_contouring_external_perimeter),
      NPS_TEXT_OPTION(z_contouring_gap_fill),
      NPS_TEXT_OPTION(z_contouring_perimeter),
      NPS_TEXT_OPTION(z_contouring_solid_infill),
      NPS_TEXT_OPTION(surface_flow_correction),
      NPS_TEXT_OPTION(nozzle_slope_compensation),
      NPS_OPTION(nozzle_tip_diameter_mm, 0.0, 10.0),
      // Resource limits
      NPS_OPTION(max_facets, 1, 2000000000),
      NPS_OPTION(max_file_size_mb, 1, 1000000),
      NPS_OPTION(max_layers, 1, 100000000),
      NPS_OPTION(max_slicing_time_s, 0.001, 1000000.0),
  };
}

#undef NPS_OPTION
#undef NPS_TEXT_OPTION

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string format_array(const double* values, std::size_t count) {
  std::string text = "[";
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) text += ", ";
    text += format_number(values[i]);
  }
  return text + "]";
}

}  // namespace

template <>
const std::vector<std::string>& enum_names<InfillPattern>() {
  static const std::vector<std::string> names = {"rectilinear", "grid", "concentric", "gyroid", "honeycomb"};
  return names;
}

template <>
const std::vector<std::string>& enum_names<SeamPosition>() {
  static const std::vector<std::string> names = {"nearest", "aligned", "rear"};
  return names;
}

template <>
const std::vector<std::string>& enum_names<IroningType>() {
  static const std::vector<std::string> names = {"off", "top", "topmost"};
  return names;
}

template <>
const std::vector<std::string>& enum_names<CollisionModel>() {
  static const std::vector<std::string> names = {"cone", "urdf", "both"};
  return names;
}

template <>
const std::vector<std::string>& enum_names<SupportMode>() {
  static const std::vector<std::string> names = {"off", "everywhere", "buildplate_only"};
  return names;
}

template <>
const std::vector<std::string>& enum_names<SupportPattern>() {
  static const std::vector<std::string> names = {"rectilinear", "grid"};
  return names;
}

const std::vector<OptionSpec>& option_table() {
  static const std::vector<OptionSpec> table = build_option_table();
  return table;
}

const OptionSpec* find_option(const std::string& key) {
  for (const OptionSpec& spec : option_table()) {
    if (key == spec.key) return &spec;
  }
  return nullptr;
}

std::string closest_option_key(const std::string& key) {
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const OptionSpec& spec : option_table()) {
    const std::size_t distance = edit_distance(key, spec.key);
    if (distance < best_distance) {
      best_distance = distance;
      best = spec.key;
    }
  }
  // A third of the key may be mistyped; further away the suggestion would only confuse.
  const std::size_t plausible = std::max<std::size_t>(2, key.size() / 3);
  return best_distance <= plausible ? best : std::string();
}

std::string option_unit(const std::string& key) {
  static const std::pair<const char*, const char*> kSuffixUnits[] = {
      {"_mm_s2", "mm/s^2"}, {"_mm_s", "mm/s"},    {"_mm", "mm"},     {"_deg", "deg"},
      {"_percent", "%"},    {"_c", "degC"},       {"_mb", "MB"},     {"_g_cm3", "g/cm^3"},
      {"_layers", "layers"}, {"_s", "s"},
  };
  for (const auto& [suffix, unit] : kSuffixUnits) {
    if (ends_with(key, suffix)) return unit;
  }
  return "";
}

std::string format_number(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  double rounded = std::round(value * scale) / scale;
  if (rounded == 0.0) rounded = 0.0;  // turns -0 into 0
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, rounded, std::chars_format::fixed, decimals);
  std::string text(buffer, result.ptr);
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  return text;
}

std::optional<std::string> format_option(const PrintConfig& config, const std::string& key) {
  const OptionSpec* spec = find_option(key);
  if (!spec) return std::nullopt;
  return std::visit(
      [&config](auto member) -> std::string {
        using Value = std::decay_t<decltype(config.*member)>;
        const Value& value = config.*member;
        if constexpr (std::is_same_v<Value, double>) {
          return format_number(value);
        } else if constexpr (std::is_same_v<Value, bool>) {
          return value ? "true" : "false";
        } else if constexpr (std::is_same_v<Value, int> || std::is_same_v<Value, long>) {
          return std::to_string(value);
        } else if constexpr (std::is_same_v<Value, std::string>) {
          return value;
        } else if constexpr (std::is_enum_v<Value>) {
          return enum_names<Value>().at(static_cast<std::size_t>(value));
        } else {
          return format_array(value.data(), value.size());
        }
      },
      spec->member);
}

}  // namespace nps
