# One straight move of a job's toolpath (msg/Toolpath.msg): one G0/G1 line of its G-code (or a
# G28/G92 that sets the position). Frame print_bed, metres and seconds. A segment runs from the
# end of the segment before it (the first from Toolpath.start) to 'end'.

# kind: what the machine does.
uint8 EXTRUDE=0        # the tip moves and lays material
uint8 TRAVEL=1         # the tip moves and lays none (extrusion <= 0: a retract may ride along)
uint8 RETRACT=2        # only the filament moves back; end is where the segment starts
uint8 UNRETRACT=3      # only the filament moves forward (primes after a retract); end as above
uint8 SET_POSITION=4   # G28 / G92: the machine takes 'end' as its position without moving

# role: the feature an extrusion prints, after the G-code's ;TYPE: comment (nonplanar shells
# too: their surface_id marks them).
uint8 ROLE_NONE=0               # travels, retracts, and moves before any ;TYPE: (start G-code)
uint8 ROLE_EXTERNAL_PERIMETER=1
uint8 ROLE_PERIMETER=2
uint8 ROLE_GAP_FILL=3
uint8 ROLE_INTERNAL_INFILL=4
uint8 ROLE_SOLID_INFILL=5       # internal and bottom solid layers
uint8 ROLE_TOP_SOLID_INFILL=6   # the visible top surface
uint8 ROLE_SKIRT_BRIM=7
uint8 ROLE_IRONING=8            # the nozzle smoothing a top surface again with little flow
uint8 ROLE_BRIDGE_INFILL=9
uint8 ROLE_OVERHANG_PERIMETER=10
uint8 ROLE_SUPPORT_MATERIAL=11
uint8 ROLE_SUPPORT_INTERFACE=12

geometry_msgs/Pose end   # the tool tip after the move; the pose's z axis is the tool axis (from
                         # the tip up the nozzle): identity here, the 3-axis method keeps it vertical
uint8 kind
uint8 role               # ROLE_NONE unless kind is EXTRUDE
float64 width            # m, extrusion width (the last ;WIDTH:; 0 before any)
float64 layer_height     # m, the height of the material laid (the last ;HEIGHT:; 0 before any)
float64 extrusion        # m of filament pushed by this segment (negative: retracted)
float64 feed_rate        # m/s, the G-code's F in force (machine limits may slow it)
int32 layer              # 0-based layer (;LAYER_CHANGE count - 1); -1 before the first layer
int32 surface_id         # the nonplanar surface an extrusion's shell belongs to (;NONPLANAR:);
                         # -1 if planar or not an extrusion
float64 surface_depth    # m, how far that shell lies below its surface (0 if planar)
uint32 gcode_line        # 1-based line of the G-code file this segment comes from (SET_POSITION:
                         # the line of the move after the G28/G92)
