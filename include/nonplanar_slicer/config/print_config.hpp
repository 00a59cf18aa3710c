// Every user option of the slicer, typed, with units in the names, and how profiles set them.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace nps {

// Sparse infill. Honeycomb is the hexagonal (2D) one, the same cells in every layer; gyroid is
// the 3D gyroid cut at each layer's height.
enum class InfillPattern { Rectilinear, Grid, Concentric, Gyroid, Honeycomb };
enum class SeamPosition { Nearest, Aligned, Rear };
// Ironing: a second pass over top surfaces with little flow. Top: every top surface (and the
// top shell of every nonplanar surface, along the surface); topmost: only top areas with
// nothing of the part above them anywhere (seen from straight above), and the nonplanar tops.
enum class IroningType { Off, Top, Topmost };
// Which printhead model judges the nonplanar surfaces: the thesis's cone (2D, per layer), the
// URDF head in FCL against an OctoMap of the printed volume, or both (the cone first).
enum class CollisionModel { Cone, Urdf, Both };
// Support material: none, under every overhang (also standing on the part), or only where the
// column reaches the bed with nothing of the part below it.
enum class SupportMode { Off, Everywhere, BuildplateOnly };
// Support lines: parallel lines that stack layer on layer, or a grid of two crossing sets.
enum class SupportPattern { Rectilinear, Grid };

// Flat on purpose: the YAML keys are these member names, so profiles, --set and the ROS
// service all speak the same words. Stages take narrower option structs built from this.
struct PrintConfig {
  // Layers
  double layer_height_mm = 0.2;
  double first_layer_height_mm = 0.3;

  // Machine
  std::string printer_name = "generic";
  double nozzle_diameter_mm = 0.4;
  double filament_diameter_mm = 1.75;
  double filament_density_g_cm3 = 1.24;  // PLA; only for the filament weight in the G-code footer
  std::array<double, 2> bed_size_mm = {200.0, 200.0};
  double max_print_height_mm = 200.0;

  // Extrusion
  double extrusion_width_mm = 0.45;
  double first_layer_extrusion_width_mm = 0.0;  // 0: same as extrusion_width_mm
  double extrusion_multiplier = 1.0;
  int perimeters = 2;
  bool external_perimeters_first = false;
  bool gap_fill = true;
  int top_solid_layers = 3;
  int bottom_solid_layers = 3;
  double infill_density_percent = 20.0;
  InfillPattern infill_pattern = InfillPattern::Rectilinear;
  double infill_angle_deg = 45.0;          // rectilinear alternates this and +90 per layer
  double infill_overlap_percent = 15.0;    // of extrusion width, infill into the perimeters
  SeamPosition seam_position = SeamPosition::Aligned;
  IroningType ironing = IroningType::Off;
  double ironing_flow_percent = 15.0;  // of a solid layer's volume over the ironed area
  double ironing_spacing_mm = 0.1;     // between ironing lines
  double ironing_speed_mm_s = 15.0;
  double resolution_mm = 0.0125;           // Douglas-Peucker tolerance

  // Skirt and brim
  int skirts = 1;
  double skirt_distance_mm = 6.0;
  int skirt_height_layers = 1;
  double brim_width_mm = 0.0;

  // Speeds
  double perimeter_speed_mm_s = 45.0;
  double external_perimeter_speed_mm_s = 30.0;
  double gap_fill_speed_mm_s = 20.0;
  double infill_speed_mm_s = 60.0;
  double solid_infill_speed_mm_s = 45.0;
  double top_solid_infill_speed_mm_s = 30.0;
  double skirt_speed_mm_s = 30.0;
  double first_layer_speed_mm_s = 20.0;
  double travel_speed_mm_s = 150.0;

  // Retraction
  double retract_length_mm = 1.0;
  double retract_speed_mm_s = 35.0;
  double retract_lift_mm = 0.0;
  double retract_before_travel_mm = 2.0;  // shorter travels do not retract

  // Temperatures and cooling
  int temperature_c = 210;
  int first_layer_temperature_c = 215;
  int bed_temperature_c = 60;
  int first_layer_bed_temperature_c = 60;
  int fan_speed_percent = 100;      // the fan for layers that take long enough
  int disable_fan_first_layers = 1;  // the fan stays off for this many layers (bed adhesion)
  // Cooling of short layers (PrusaSlicer's meaning): a layer estimated to take less than
  // min_layer_time_s has all its extrusions slowed by one factor so it takes that long, none
  // below min_print_speed_mm_s (0: no slow-down). The fan rises linearly from
  // fan_speed_percent, at fan_below_layer_time_s, to max_fan_speed_percent at min_layer_time_s
  // and below, judged on the layer's time before the slow-down (0: a fixed fan).
  double min_layer_time_s = 0.0;
  double min_print_speed_mm_s = 10.0;
  int max_fan_speed_percent = 100;
  double fan_below_layer_time_s = 0.0;

  // G-code
  bool use_relative_e_distances = false;
  // Templates; {temperature_c}, {bed_temperature_c}, {first_layer_temperature_c},
  // {first_layer_bed_temperature_c} and any other numeric key in braces are replaced.
  std::string start_gcode = "G28 ; home all axes\nG1 Z5 F5000 ; lift nozzle\n";
  std::string end_gcode = "M104 S0 ; heater off\nM140 S0 ; bed off\nM107 ; fan off\nG28 X0 ; home X\nM84 ; motors off\n";

  // Machine limits, used for the time estimate (and later for the Z speed limit)
  double machine_max_feedrate_x_mm_s = 300.0;
  double machine_max_feedrate_y_mm_s = 300.0;
  double machine_max_feedrate_z_mm_s = 12.0;
  double machine_max_feedrate_e_mm_s = 120.0;
  double machine_max_acceleration_x_mm_s2 = 3000.0;
  double machine_max_acceleration_y_mm_s2 = 3000.0;
  double machine_max_acceleration_z_mm_s2 = 100.0;
  double machine_max_acceleration_e_mm_s2 = 5000.0;
  double machine_acceleration_mm_s2 = 1500.0;  // default acceleration of printing moves
  double machine_max_jerk_xy_mm_s = 10.0;
  double machine_max_jerk_z_mm_s = 0.4;
  double machine_max_jerk_e_mm_s = 5.0;

  // Nonplanar top layers (Ahlers 2018); names as in the original Slic3r fork where it had them
  bool nonplanar_layers = true;
  double nonplanar_max_angle_deg = 20.0;   // steepest facet a surface may hold
  double nonplanar_max_height_mm = 10.0;   // largest z-extent of one surface
  double nonplanar_min_area_mm2 = 20.0;    // smaller surfaces stay planar
  // The printhead as a cone around the nozzle: material above this angle from the tip, up to
  // this height, would hit the head; no slope steeper than the cone can be printed (thesis
  // 4.1). Ultimaker 2 whole head: 8 deg up to 50 mm; its nozzle only: 45 deg up to 7.5 mm. The
  // default is the E3D V6 nozzle of the default URDF (42.7 deg for 3 mm), which judges the rest.
  double printhead_cone_angle_deg = 40.0;
  double printhead_cone_height_mm = 3.0;
  // Both: the cone and the real head of printhead_urdf judge together (reachability check).
  CollisionModel collision_model = CollisionModel::Both;
  // The printer's URDF (relative to the package or absolute); needed by the urdf model. The
  // default is the generic printer's slim head.
  std::string printhead_urdf = "urdf/e3d_slim.urdf";
  double collision_voxel_mm = 0.25;          // OctoMap resolution of the printed volume
  double collision_sample_spacing_mm = 0.5;  // nozzle positions checked along each path
  // The tip touches what it prints: material this close to it is no collision.
  double collision_tip_clearance_mm = 0.3;

  // Support, bridges and overhangs (issue 12). An overhang is the part of a layer farther out
  // than the layer below by more than layer height x tan(support_threshold_deg): the threshold
  // is the wall's angle from vertical (45 deg walls hold themselves, 70 deg ones do not).
  SupportMode support = SupportMode::Off;
  double support_threshold_deg = 50.0;
  SupportPattern support_pattern = SupportPattern::Rectilinear;
  double support_spacing_mm = 2.0;       // between support lines
  double support_z_distance_mm = 0.2;    // air between support and the part above (and below)
  double support_xy_distance_mm = 0.3;   // air between support beads and the part's walls
  int support_interface_layers = 2;      // dense layers at the top of the support
  double support_interface_spacing_mm = 0.4;  // at or below the line spacing: solid
  double support_speed_mm_s = 60.0;
  double support_interface_speed_mm_s = 40.0;
  double bridge_flow_ratio = 1.0;        // of the normal line volume, for bridge infill
  double bridge_speed_mm_s = 25.0;
  // Bridges whose lines span farther than this over air get support instead (0: no limit, as
  // PrusaSlicer's "don't support bridges"): a long span sags.
  double bridge_max_length_mm = 0.0;
  double overhang_speed_mm_s = 15.0;     // walls over air

  // Top surface finish (issue 15). Z contouring: the top-layer paths of the roles below that are
  // no nonplanar shell move in z, within their layer's slab, onto the model's top above them
  // wherever the head clears what was printed before; layers starting below
  // z_contouring_min_z_mm stay flat (the first layer always does).
  // Off by default until it is cheap enough: on the 1,000,000-facet quarter sphere it doubles the
  // planar slice's time and adds 100 MiB (bench/planar_vs_cura).
  bool z_contouring = false;
  double z_contouring_min_z_mm = 0.0;
  bool z_contouring_top_solid_infill = true;
  bool z_contouring_external_perimeter = true;
  bool z_contouring_gap_fill = true;
  // On slopes steeper than about atan(layer height / perimeter ring width) the top of a layer is
  // mostly its inner perimeters and the solid infill beside them: they are contoured too.
  bool z_contouring_perimeter = true;
  bool z_contouring_solid_infill = true;
  // Paths whose z changes extrude the volume they fill (horizontal length x line spacing x the
  // vertical height of their bead) instead of their 3D length x the planar cross-section.
  bool surface_flow_correction = true;
  // Jin et al. 2017: on a slope along the path the flat tip of the nozzle rides higher by
  // nozzle_tip_diameter_mm / 2 * sin(slope), so it does not plough through the bead it lays.
  bool nozzle_slope_compensation = false;
  double nozzle_tip_diameter_mm = 0.0;  // the flat of the tip; 0: 2 x nozzle_diameter_mm

  // Placement of the part
  double scale = 1.0;
  std::array<double, 3> rotation_deg = {0.0, 0.0, 0.0};  // about X, then Y, then Z
  std::array<double, 3> translation_mm = {0.0, 0.0, 0.0};  // used when center_on_bed is false
  bool center_on_bed = true;
  // Several parts in one job: the gap between parts arranged on the bed (those centred on it).
  double part_spacing_mm = 6.0;
  // Prints the parts one after the other instead of together; the URDF printer (printhead_urdf)
  // judges whether its head and gantry clear the parts printed before.
  bool sequential_printing = false;

  // Resource limits (untrusted input)
  long max_facets = 20000000;
  long max_file_size_mb = 2048;
  // 200 mm at the thinnest layer is 20000 layers; far more means a unit mistake or a hostile request.
  long max_layers = 100000;
  // A job that runs longer stops with an error, so an unattended cell gets an answer.
  double max_slicing_time_s = 600.0;
};

// Reads the YAML profile at 'path' over the defaults. Unknown keys, wrong types and values out
// of range are InputErrors naming the file, the key and the allowed range.
PrintConfig load_profile(const std::string& path);

// Applies YAML text (same keys as a profile) over 'config'; 'source' names it in errors.
void apply_yaml(PrintConfig& config, const std::string& yaml_text, const std::string& source);

// Sets one option from its text form ("layer_height_mm", "0.3"), as the CLI's --set does.
void set_option(PrintConfig& config, const std::string& key, const std::string& value);

// Checks ranges and combinations (layer height within the nozzle, something to print, ...);
// throws InputError with the key(s) and the allowed range.
void validate(const PrintConfig& config);

// Finds a profile by name under 'profiles_dir' ("ultimaker2" -> profiles_dir/ultimaker2.yaml)
// or takes 'name_or_path' as a file path; throws InputError listing the known names.
std::string resolve_profile_path(const std::string& name_or_path, const std::string& profiles_dir);

// Every option key with its type and range, for --help and error messages.
struct OptionInfo {
  std::string key;
  std::string type;   // "float", "int", "bool", "string", "enum", "float[2]", "float[3]"
  std::string range;  // "0.01..10", "rectilinear | grid | concentric", ...
};
std::vector<OptionInfo> list_options();

}  // namespace nps
