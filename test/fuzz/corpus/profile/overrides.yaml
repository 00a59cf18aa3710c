layer_height_mm: 0.15
infill_pattern: grid
bed_size_mm: [220, 220]
rotation_deg: [0, 0, 45]
nonplanar_layers: false
start_gcode: "G28\n"
