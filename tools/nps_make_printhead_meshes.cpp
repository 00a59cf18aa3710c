// Writes the printhead collision meshes of urdf/*.urdf (in metres, as URDF wants): nps_make_printhead_meshes OUT_DIR.
//
// Not a CMake target: it is run by hand when a head shape changes, and the STL files it writes
// are committed under urdf/meshes/. Build it against a configured build tree, for example:
//   g++ -std=c++17 -O2 -Iinclude -I/usr/include/eigen3 tools/nps_make_printhead_meshes.cpp \
//       build_urdf/devel/lib/libnps_io.a build_urdf/devel/lib/libnps_geometry.a -lassimp -ltbb
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"

namespace {

constexpr int kSegments = 48;
constexpr double kPi = 3.14159265358979323846;

// The polygon is circumscribed about the circle (vertex radius r / cos(pi / n)), so the mesh
// contains the round part: a collision check on it can only be stricter, never miss a touch.
double vertex_radius(double radius) { return radius / std::cos(kPi / kSegments); }

nps::Vec3 on_circle(double radius, int segment, double z) {
  const double angle = 2.0 * kPi * segment / kSegments;
  const double r = vertex_radius(radius);
  return {r * std::cos(angle), r * std::sin(angle), z};
}

int add_vertex(nps::TriangleMesh& mesh, const nps::Vec3& p) {
  mesh.vertices.push_back(p);
  return static_cast<int>(mesh.vertices.size()) - 1;
}

// Quad a-b-c-d, counter-clockwise seen from outside.
void add_quad(nps::TriangleMesh& mesh, int a, int b, int c, int d) {
  mesh.facets.push_back({a, b, c});
  mesh.facets.push_back({a, c, d});
}

// A closed frustum along +z: radius 'bottom_radius' at z = 0, 'top_radius' at z = 'height'.
nps::TriangleMesh make_frustum(double bottom_radius, double top_radius, double height) {
  nps::TriangleMesh mesh;
  const int bottom_centre = add_vertex(mesh, {0.0, 0.0, 0.0});
  const int top_centre = add_vertex(mesh, {0.0, 0.0, height});
  const int first = static_cast<int>(mesh.vertices.size());
  for (int s = 0; s < kSegments; ++s) {
    add_vertex(mesh, on_circle(bottom_radius, s, 0.0));
    add_vertex(mesh, on_circle(top_radius, s, height));
  }
  for (int s = 0; s < kSegments; ++s) {
    const int b0 = first + 2 * s, t0 = b0 + 1;
    const int b1 = first + 2 * ((s + 1) % kSegments), t1 = b1 + 1;
    add_quad(mesh, b0, b1, t1, t0);
    mesh.facets.push_back({bottom_centre, b1, b0});
    mesh.facets.push_back({top_centre, t0, t1});
  }
  return mesh;
}

// A closed ring (annulus extruded along +z) from z = 0 to 'height'.
nps::TriangleMesh make_ring(double inner_radius, double outer_radius, double height) {
  nps::TriangleMesh mesh;
  for (int s = 0; s < kSegments; ++s) {
    // The inner wall is inscribed (plain radius) so the hole is never made smaller than real.
    const double angle = 2.0 * kPi * s / kSegments;
    const nps::Vec3 inner(inner_radius * std::cos(angle), inner_radius * std::sin(angle), 0.0);
    add_vertex(mesh, on_circle(outer_radius, s, 0.0));
    add_vertex(mesh, on_circle(outer_radius, s, height));
    add_vertex(mesh, inner);
    add_vertex(mesh, inner + nps::Vec3(0.0, 0.0, height));
  }
  for (int s = 0; s < kSegments; ++s) {
    const int o0 = 4 * s, o0t = o0 + 1, i0 = o0 + 2, i0t = o0 + 3;
    const int n = 4 * ((s + 1) % kSegments);
    const int o1 = n, o1t = n + 1, i1 = n + 2, i1t = n + 3;
    add_quad(mesh, o0, o1, o1t, o0t);  // outer wall, facing out
    add_quad(mesh, i1, i0, i0t, i1t);  // inner wall, facing the axis
    add_quad(mesh, o0t, o1t, i1t, i0t);  // top
    add_quad(mesh, i0, i1, o1, o0);      // bottom
  }
  return mesh;
}

void write_mesh(const std::filesystem::path& folder, const std::string& name, nps::TriangleMesh mesh) {
  nps::compute_facet_normals(mesh);
  const std::string path = (folder / name).string();
  nps::write_stl(mesh, path);
  std::printf("%s: %zu facets\n", path.c_str(), mesh.facet_count());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\nwrites the printhead meshes of urdf/*.urdf there (metres)\n", argv[0]);
    return 2;
  }
  try {
    const std::filesystem::path folder(argv[1]);
    std::filesystem::create_directories(folder);
    // Ultimaker 2 nozzle: 0.3 mm at the tip, 45 degrees out to 3.8 mm at 3.5 mm height.
    write_mesh(folder, "ultimaker2_nozzle.stl", make_frustum(0.0003, 0.0038, 0.0035));
    // E3D V6 nozzle: 0.25 mm at the tip, out to the 3.5 mm hex-across-corners radius at 3 mm.
    write_mesh(folder, "e3d_v6_nozzle.stl", make_frustum(0.00025, 0.0035, 0.0030));
    // Radial part-cooling duct around an E3D hotend: 15 mm inside, 22 mm outside, 6 mm tall.
    write_mesh(folder, "e3d_fan_duct_ring.stl", make_ring(0.015, 0.022, 0.006));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 1;
  }
  return 0;
}
