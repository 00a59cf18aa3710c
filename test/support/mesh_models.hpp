// Meshes the tests build themselves: the thesis models, cubes, cylinders, ramps.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps::models {

// All meshes are closed, outward oriented, in millimetres, standing on z = 0 with their
// bounding box starting at x = y = 0 (callers place them).

// Axis-aligned box of 'size'.
TriangleMesh make_box(const Vec3& size);

// Cylinder of 'outer_radius' with a coaxial hole of 'inner_radius' (0: no hole).
TriangleMesh make_cylinder(double outer_radius, double inner_radius, double height, int segments);

// A hemisphere of 'radius' cut in half by a vertical plane through its centre (flat bottom,
// flat back); 'target_facets' near 3,800 for the thesis model, 1,000,000 for the big one.
TriangleMesh make_quarter_sphere(double radius, int target_facets);

// A 'size' x 'size' box whose top is tilted by 'tilt_deg' about the Y axis; lowest top edge
// at 'low_height'.
TriangleMesh make_tilted_box(double size, double low_height, double tilt_deg);

// The top 'size' x 'size' part of a sphere of 'sphere_radius' as a solid block: the cap's
// lowest point sits 'base_height' above the bed. 'grid' cells per side.
TriangleMesh make_sphere_cap_block(double sphere_radius, double size, double base_height, int grid);

// z = base_height + amplitude * sin(x * k) * cos(y * k) over 'size' x 'size' (one full wave per
// 'wavelength'), shifted so its minimum is >= base_height - amplitude. 'grid' cells per side.
TriangleMesh make_sincos_waves(double size, double amplitude, double base_height, double wavelength, int grid);

// A wedge: 'length' long in x, 'width' in y, rising at 'angle_deg' from 'base_height' at x = 0.
TriangleMesh make_ramp(double angle_deg, double length, double width, double base_height);

// A 'size' x 'size' block whose top rises at 'slope_deg' in +x from 'base_height' (the tilted
// box), with a 'post_side' x 'post_side' x 'post_height' post standing 'gap' before its low edge
// (the post at x = 0, the block from x = post_side + gap), centred in y: the head printing the
// low end of the slope would hit the post.
TriangleMesh make_slope_beside_post(double slope_deg, double size, double base_height, double post_side,
                                    double post_height, double gap);

// A sphere-cap block (as make_sphere_cap_block) between two 5 mm square posts 'gap' beyond its
// x = 0 and x = size sides, carrying a deck 'deck_thickness' thick across the block whose
// underside lies 'clearance' above the cap's top: a bridge over the dome. Closed shells that
// overlap inside (posts and deck), so the slicer unions them.
TriangleMesh make_dome_under_bridge(double sphere_radius, double size, double base_height, int grid, double gap,
                                    double clearance, double deck_thickness);

// A sphere-cap block (as make_sphere_cap_block) and, 'gap' beyond its x = size side, a 5 mm
// square post carrying a roof slab 'roof_thickness' thick whose underside lies 'clearance' above
// the cap's top and which reaches 'overhang' back over the cap. Two closed shells (post and roof
// overlap inside), so the slicer unions them.
TriangleMesh make_dome_under_roof(double sphere_radius, double size, double base_height, int grid, double gap,
                                  double overhang, double clearance, double roof_thickness);

// A 'size' square block 1 mm high whose top rises as a cone of 'slope_deg' to its apex in the
// middle, 'radius' from it (issue 15's cone).
TriangleMesh make_cone_block(double size, double radius, double slope_deg);

// A 'size' square block whose whole top is a spherical cap, up (a dome) or down (a bowl), its
// slope 'corner_deg' at the corners; its lowest top point 'base' above the bed.
TriangleMesh make_cap_block(double size, double corner_deg, double base, bool up);

// A block whose top is z = height(x, y) over [0, size_x] x [0, size_y] and whose bottom is z = 0,
// with 'grid' cells per side on the top, bottom and walls so all edges are shared; 'model' names
// it in errors. 'height' must stay > 0.
TriangleMesh make_heightfield_block(double size_x, double size_y, int grid,
                                    const std::function<double(double, double)>& height, const std::string& model);

// Several closed shells, each moved by its offset, as one mesh (overlapping shells are allowed:
// the slicer unions them); throws when one is not closed and outward.
TriangleMesh make_shells(const std::vector<std::pair<TriangleMesh, Vec3>>& shells, const std::string& model);

// The facets of 'mesh' as a file would hold them (with its normals), for tests that damage a
// model before building it again.
FacetSoup to_facet_soup(const TriangleMesh& mesh);

// Analytic values the tests compare against.
double quarter_sphere_section_area(double radius, double z);  // area of the slice at z

}  // namespace nps::models
