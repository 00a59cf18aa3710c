# A job's toolpath for a cell that does not speak G-code: every move of the job's G-code, in print
# order (what the G-code file says, segment by segment). header.frame_id is print_bed (the G-code
# origin); metres and seconds. toolpath_to_trajectory turns it into a joint trajectory.
Header header
string job_id
geometry_msgs/Point start          # where the tip is before the first segment
float64 filament_diameter          # m: volume = extrusion * pi * filament_diameter^2 / 4
nonplanar_slicer/ToolpathSegment[] segments
