// Meshes with overhangs the support tests build: a T, a sphere, leaning walls, a bridge on two pillars.
#pragma once

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps::models {

// A 'column' x 'column' x 'column_height' column under a 'cap' x 'cap' x 'cap_height' slab,
// centred on it: the slab overhangs the column on all four sides.
TriangleMesh make_t_part(double column, double column_height, double cap, double cap_height);

// A UV sphere of 'radius' with 'latitudes' rings (twice as many longitudes), resting on its pole.
TriangleMesh make_sphere(double radius, int latitudes);

// A block 'base' long in x at the bed, 'depth' in y and 'height' tall whose +x side leans out
// 'lean_deg' from vertical (its top is base + height * tan(lean_deg) long).
TriangleMesh make_leaning_block(double base, double depth, double height, double lean_deg);

// Two 'pillar' x 'depth' x 'height' pillars 'span' apart in x under a deck 'deck_thickness'
// thick lying on both: the deck between them is a bridge.
TriangleMesh make_bridge_on_pillars(double pillar, double depth, double height, double span, double deck_thickness);

}  // namespace nps::models
