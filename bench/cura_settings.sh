# shellcheck shell=bash
# cura_settings.sh: explicit CuraEngine 4.13 settings equivalent to nps_slice's generic_marlin profile
# with 0.3 mm layers, 2 perimeters and 20 % rectilinear infill (sourced by bench/planar_vs_cura).
#
# CuraEngine reads only the `default_value`s of fdmprinter.def.json and never evaluates the
# `value` formulas (Cura's front end does that), so every setting that matters is given here,
# with the number the formula would give for these inputs where our profile has no counterpart.
# Keys: /usr/share/cura/resources/definitions/fdmprinter.def.json (Debian package `cura`).
# Each entry is KEY=VALUE; planar_vs_cura passes them as `-s KEY=VALUE`, globally and again for
# extruder 0 (fdmextruder.def.json gives the extruder its own material_diameter of 2.85 mm).

CURA_SETTINGS=(
  # Machine: generic_marlin.yaml (200 x 200 x 200 mm, 0.4 mm nozzle, 1.75 mm filament, Marlin)
  machine_width=200
  machine_depth=200
  machine_height=200
  gantry_height=200
  machine_center_is_zero=false
  machine_heated_bed=true
  machine_extruder_count=1
  "machine_gcode_flavor=RepRap (Marlin/Sprinter)"
  machine_nozzle_size=0.4
  material_diameter=1.75
  center_object=true
  machine_max_feedrate_x=200
  machine_max_feedrate_y=200
  machine_max_feedrate_z=12
  machine_max_feedrate_e=120
  machine_max_acceleration_x=1500
  machine_max_acceleration_y=1500
  machine_max_acceleration_z=100
  machine_max_acceleration_e=5000
  machine_acceleration=1000
  machine_max_jerk_xy=10
  machine_max_jerk_z=0.4
  machine_max_jerk_e=5
  acceleration_enabled=false
  jerk_enabled=false
  relative_extrusion=false
  material_flow=100

  # Layers: layer_height_mm=0.3, first_layer_height_mm=0.3
  layer_height=0.3
  layer_height_0=0.3
  slicing_tolerance=middle
  adaptive_layer_height_enabled=false
  # Douglas-Peucker tolerance, our resolution_mm (Cura's default deviation is 0.025)
  meshfix_maximum_resolution=0.5
  meshfix_maximum_deviation=0.0125
  meshfix_maximum_travel_resolution=0.8

  # Line widths: extrusion_width_mm=0.45 everywhere, first layer too
  line_width=0.45
  wall_line_width=0.45
  wall_line_width_0=0.45
  wall_line_width_x=0.45
  skin_line_width=0.45
  infill_line_width=0.45
  skirt_brim_line_width=0.45
  initial_layer_line_width_factor=100

  # Walls: perimeters=2, inner walls first (external_perimeters_first=false), gaps filled
  wall_line_count=2
  wall_thickness=0.9
  wall_0_inset=0
  outer_inset_first=false
  optimize_wall_printing_order=false
  fill_perimeter_gaps=everywhere
  fill_outline_gaps=false
  wall_0_wipe_dist=0
  # seam_position=aligned: the nearest Cura has is a fixed seam at the back of the bed
  z_seam_type=back
  z_seam_relative=false
  z_seam_x=100
  z_seam_y=600

  # Top/bottom: 3 solid layers each, rectilinear ("lines"); preshrink/expand as Cura computes them
  top_layers=3
  bottom_layers=3
  initial_bottom_layers=3
  top_thickness=0.9
  bottom_thickness=0.9
  top_bottom_thickness=0.9
  top_bottom_pattern=lines
  top_bottom_pattern_0=lines
  roofing_layer_count=0
  roofing_line_width=0.45
  skin_outline_count=1
  skin_overlap=5
  skin_overlap_mm=0.0225
  skin_preshrink=0.9
  top_skin_preshrink=0.9
  bottom_skin_preshrink=0.9
  expand_skins_expand_distance=0.9
  top_skin_expand_distance=0.9
  bottom_skin_expand_distance=0.9
  min_skin_width_for_expansion=0
  ironing_enabled=false

  # Infill: 20 % rectilinear at 45/135 deg alternating, 15 % overlap, no wipe.
  # "lines": infill_line_distance = infill_line_width * 100 / density = 0.45 * 100 / 20
  infill_sparse_density=20
  infill_pattern=lines
  infill_line_distance=2.25
  infill_sparse_thickness=0.3
  infill_overlap=15
  infill_overlap_mm=0.0675
  infill_wipe_dist=0
  infill_before_walls=false
  zig_zaggify_infill=false
  connect_infill_polygons=false
  infill_multiplier=1
  infill_wall_line_count=0
  gradual_infill_steps=0
  "infill_angles=[ ]"
  "skin_angles=[ ]"

  # Skirt: 1 loop, 6 mm from the part, first layer only (no minimal length)
  adhesion_type=skirt
  skirt_line_count=1
  skirt_gap=6
  skirt_brim_minimal_length=0

  # Speeds (mm/s). Cura has one speed for all top/bottom skin; ours is 45 internal / 30 top.
  speed_print=60
  speed_infill=60
  speed_wall=45
  speed_wall_0=30
  speed_wall_x=45
  speed_topbottom=45
  speed_roofing=30
  speed_travel=150
  speed_layer_0=20
  speed_print_layer_0=20
  speed_travel_layer_0=150
  skirt_brim_speed=30
  speed_slowdown_layers=1
  speed_z_hop=12

  # Retraction: 2 mm at 40 mm/s, 0.2 mm lift, only for travels of 2 mm or more; no combing
  # (our slicer does not comb, it retracts and lifts instead), no wipes.
  retraction_enable=true
  retraction_amount=2
  retraction_speed=40
  retraction_retract_speed=40
  retraction_prime_speed=40
  retraction_min_travel=2
  retraction_extrusion_window=2
  retraction_count_max=90
  retraction_hop_enabled=true
  retraction_hop=0.2
  retraction_hop_only_when_collides=false
  retract_at_layer_change=false
  retraction_combing=off
  travel_avoid_other_parts=false
  wipe_retraction_enable=false
  wipe_hop_enable=false

  # Temperatures and fan: 205/210 C nozzle, 60/65 C bed, fan 100 % from layer 2 (1-based)
  default_material_print_temperature=205
  material_print_temperature=205
  material_print_temperature_layer_0=210
  material_initial_print_temperature=205
  material_final_print_temperature=205
  default_material_bed_temperature=60
  material_bed_temperature=60
  material_bed_temperature_layer_0=65
  cool_fan_enabled=true
  cool_fan_speed=100
  cool_fan_speed_min=100
  cool_fan_speed_max=100
  cool_fan_speed_0=0
  cool_fan_full_at_height=0.3
  cool_fan_full_layer=2
  cool_min_layer_time=0
  cool_min_layer_time_fan_speed_max=0
  cool_lift_head=false

  # Everything else our profile does not do
  support_enable=false
  prime_tower_enable=false
  prime_blob_enable=false
  ooze_shield_enabled=false
  draft_shield_enabled=false
  magic_spiralize=false
  coasting_enable=false
  bridge_settings_enabled=false

  # Start/end G-code of generic_marlin.yaml with its placeholders filled in. Cura still writes
  # its own M140/M104/M190/M109 before it (material_*_temp_prepend).
  "machine_start_gcode=M140 S65 ; start heating the bed
M104 S210 ; start heating the nozzle
G28 ; home all axes
M190 S65 ; wait for the bed
M109 S210 ; wait for the nozzle
G1 Z5 F600 ; lift the nozzle
G92 E0
G1 X5 Y5 F6000 ; to the bed corner
G1 Z0.3 F600
G1 X60 E9 F1000 ; prime line
G92 E0"
  "machine_end_gcode=M104 S0 ; nozzle heater off
M140 S0 ; bed heater off
M107 ; fan off
G91 ; relative moves
G1 Z10 F600 ; lift the nozzle
G90 ; absolute moves
G28 X0 ; park X
M84 ; motors off"
)

# Settings that belong to the extruder train (fdmextruder.def.json defines them again).
CURA_EXTRUDER_SETTINGS=(
  machine_nozzle_size=0.4
  material_diameter=1.75
)

# Prints nothing; fills the array named by $1 with the CuraEngine arguments that come before
# `-l MODEL`: -j fdmprinter.def.json, the global -s settings, then -e0 and the extruder ones.
cura_setting_args() {
  local -n _out=$1
  local definitions=${2:-/usr/share/cura/resources/definitions/fdmprinter.def.json}
  _out=(-j "$definitions")
  local kv
  for kv in "${CURA_SETTINGS[@]}"; do _out+=(-s "$kv"); done
  _out+=(-e0)
  for kv in "${CURA_EXTRUDER_SETTINGS[@]}"; do _out+=(-s "$kv"); done
}
