# Ultimaker 2 with the printhead reduced to its nozzle (thesis: 45 degrees up to 7.5 mm): more
# surfaces pass the collision check; only right when nothing else of the head comes that low.
inherits: ultimaker2
printer_name: Ultimaker 2 (nozzle only)
printhead_cone_angle_deg: 45
printhead_cone_height_mm: 7.5
