# A generic 1.75 mm Marlin printer with a 200 x 200 mm bed and a slow leadscrew Z axis.
printer_name: Generic Marlin
nozzle_diameter_mm: 0.4
filament_diameter_mm: 1.75
bed_size_mm: [200, 200]
max_print_height_mm: 200

layer_height_mm: 0.2
first_layer_height_mm: 0.3
extrusion_width_mm: 0.45

retract_length_mm: 2
retract_speed_mm_s: 40
retract_lift_mm: 0.2
retract_before_travel_mm: 2

temperature_c: 205
first_layer_temperature_c: 210
bed_temperature_c: 60
first_layer_bed_temperature_c: 65
fan_speed_percent: 100
disable_fan_first_layers: 1
# Short layers are slowed down (to 10 mm/s at the slowest) so each takes at least 5 s, and the
# plastic of one layer has set before the next goes on.
min_layer_time_s: 5
min_print_speed_mm_s: 10

machine_max_feedrate_x_mm_s: 200
machine_max_feedrate_y_mm_s: 200
machine_max_feedrate_z_mm_s: 12
machine_max_feedrate_e_mm_s: 120
machine_max_acceleration_x_mm_s2: 1500
machine_max_acceleration_y_mm_s2: 1500
machine_max_acceleration_z_mm_s2: 100
machine_max_acceleration_e_mm_s2: 5000
machine_acceleration_mm_s2: 1000
machine_max_jerk_xy_mm_s: 10
machine_max_jerk_z_mm_s: 0.4
machine_max_jerk_e_mm_s: 5

start_gcode: |
  M140 S{first_layer_bed_temperature_c} ; start heating the bed
  M104 S{first_layer_temperature_c} ; start heating the nozzle
  G28 ; home all axes
  M190 S{first_layer_bed_temperature_c} ; wait for the bed
  M109 S{first_layer_temperature_c} ; wait for the nozzle
  G1 Z5 F600 ; lift the nozzle
  G92 E0
  G1 X5 Y5 F6000 ; to the bed corner
  G1 Z0.3 F600
  G1 X60 E9 F1000 ; prime line
  G92 E0
end_gcode: |
  M104 S0 ; nozzle heater off
  M140 S0 ; bed heater off
  M107 ; fan off
  G91 ; relative moves
  G1 Z10 F600 ; lift the nozzle
  G90 ; absolute moves
  G28 X0 ; park X
  M84 ; motors off

# The printhead the reachability check tests: both = the cone (the thesis's model) and the links
# of printhead_urdf together, as one underside (cone or urdf alone also work); FCL against an
# OctoMap of the toolpaths reviews the result when the printed volume is asked for
collision_model: both
printhead_urdf: urdf/e3d_slim.urdf
# The cone of both is the E3D V6 nozzle's (its flank rises at 42.7 degrees for 3 mm; the code's
# default too); above it the URDF's heater block, fan duct and carriage judge. The thesis's
# 8 degree cone of a whole Ultimaker 2 head would allow no slope above 8 degrees.
printhead_cone_angle_deg: 40
printhead_cone_height_mm: 3
