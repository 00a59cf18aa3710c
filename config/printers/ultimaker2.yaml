# Ultimaker 2 (the printer of the nonplanar-layers thesis) with RepRap/Marlin flavour G-code.
printer_name: Ultimaker 2
nozzle_diameter_mm: 0.4
filament_diameter_mm: 2.85
bed_size_mm: [223, 223]
max_print_height_mm: 205

layer_height_mm: 0.2
first_layer_height_mm: 0.3
extrusion_width_mm: 0.45

# Bowden extruder: long, fast retractions
retract_length_mm: 4.5
retract_speed_mm_s: 25
retract_lift_mm: 0
retract_before_travel_mm: 2

temperature_c: 210
first_layer_temperature_c: 210
bed_temperature_c: 60
first_layer_bed_temperature_c: 60
fan_speed_percent: 100
disable_fan_first_layers: 1
# Short layers are slowed down (to 10 mm/s at the slowest) so each takes at least 5 s, and the
# plastic of one layer has set before the next goes on.
min_layer_time_s: 5
min_print_speed_mm_s: 10

# Ultimaker 2 Marlin defaults (Configuration.h of the UM2 firmware)
machine_max_feedrate_x_mm_s: 300
machine_max_feedrate_y_mm_s: 300
machine_max_feedrate_z_mm_s: 40
machine_max_feedrate_e_mm_s: 45
machine_max_acceleration_x_mm_s2: 3000
machine_max_acceleration_y_mm_s2: 3000
machine_max_acceleration_z_mm_s2: 100
machine_max_acceleration_e_mm_s2: 10000
machine_acceleration_mm_s2: 3000
machine_max_jerk_xy_mm_s: 20
machine_max_jerk_z_mm_s: 0.4
machine_max_jerk_e_mm_s: 5

start_gcode: |
  M140 S{first_layer_bed_temperature_c} ; start heating the bed
  M104 S{first_layer_temperature_c} ; start heating the nozzle
  G28 ; home all axes
  M190 S{first_layer_bed_temperature_c} ; wait for the bed
  M109 S{first_layer_temperature_c} ; wait for the nozzle
  G1 Z15 F1200 ; lower the bed 15 mm for priming
  G92 E0
  G1 E6 F200 ; prime the nozzle
  G92 E0
end_gcode: |
  M104 S0 ; nozzle heater off
  M140 S0 ; bed heater off
  M107 ; fan off
  G91 ; relative moves
  G1 E-1 F300 ; relieve the nozzle pressure
  G1 Z0.5 E-5 F9000 ; lift and retract further
  G90 ; absolute moves
  G28 X0 Y0 ; park the head
  M84 ; motors off

# Nonplanar top layers. The printhead as a cone around the nozzle (thesis, Ultimaker 2, whole
# head: 8 degrees up to 50 mm); ultimaker2_nozzle_only.yaml models the nozzle alone.
nonplanar_layers: true
nonplanar_max_angle_deg: 20
nonplanar_max_height_mm: 10
nonplanar_min_area_mm2: 20
printhead_cone_angle_deg: 8
printhead_cone_height_mm: 50

# The printhead the reachability check tests: both = the cone and the links of printhead_urdf
# together, as one underside (cone or urdf alone also work)
collision_model: both
printhead_urdf: urdf/ultimaker2.urdf
