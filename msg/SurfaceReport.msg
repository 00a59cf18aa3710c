# One candidate nonplanar surface and what the slicer decided about it.
uint32 id
float64 area          # m^2
float64 z_min         # m, in print_bed
float64 z_max         # m
float64 max_slope     # rad
string verdict        # accepted | clipped | rejected
float64 area_kept     # m^2, for clipped surfaces
string reason         # why clipped or rejected ("collision at layer 12", "too high", ...)
