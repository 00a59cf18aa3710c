// Builds the procedural test meshes (thesis models, boxes, cylinders, ramps) as closed outward meshes.
#include "support/mesh_models.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace nps::models {
namespace {

// Collects facets given counter-clockwise as seen from outside, then builds the indexed mesh.
// Shared corners must come from the same double value so they merge exactly.
class SoupBuilder {
 public:
  void add_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    soup_.facets.push_back({a.cast<float>(), b.cast<float>(), c.cast<float>()});
    soup_.normals.push_back((b - a).cross(c - a).normalized().cast<float>());
  }
  void add_quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    add_triangle(a, b, c);
    add_triangle(a, c, d);
  }
  void reserve(std::size_t facets) {
    soup_.facets.reserve(facets);
    soup_.normals.reserve(facets);
  }
  TriangleMesh build(const std::string& model) const {
    MeshReport report;
    TriangleMesh mesh = build_mesh(soup_, &report);
    // Measured on the facets as given: build_mesh would quietly turn an inside-out model around.
    double six_volume = 0.0;
    for (const auto& f : soup_.facets) six_volume += f[0].cast<double>().dot(f[1].cast<double>().cross(f[2].cast<double>()));
    if (six_volume <= 0.0) throw std::logic_error(model + " model is inside out");
    // A model that is not closed and outward would make every test built on it meaningless.
    if (!report.watertight() || report.flipped_facets != 0)
      throw std::logic_error(model + " model is not watertight and consistently oriented: " +
                             std::to_string(report.open_edges) + " open edges, " +
                             std::to_string(report.flipped_facets) + " flipped facets");
    return mesh;
  }

 private:
  FacetSoup soup_;
};

// Six quad faces between a bottom and a top quadrilateral, both listed counter-clockwise from
// above starting at the (0, 0) corner. Faces of zero area (a wedge's sharp end) are dropped by
// build_mesh.
void add_hexahedron(SoupBuilder& builder, const std::array<Vec3, 4>& b, const std::array<Vec3, 4>& t) {
  builder.add_quad(b[0], b[3], b[2], b[1]);  // bottom, facing down
  builder.add_quad(t[0], t[1], t[2], t[3]);  // top
  for (int k = 0; k < 4; ++k) {
    const std::size_t i = static_cast<std::size_t>(k), j = static_cast<std::size_t>((k + 1) % 4);
    builder.add_quad(b[i], b[j], t[j], t[i]);
  }
}

}  // namespace

TriangleMesh make_heightfield_block(double size_x, double size_y, int grid,
                                    const std::function<double(double, double)>& height,
                                    const std::string& model) {
  if (grid < 1) throw std::invalid_argument(model + ": grid must be at least 1 cell per side");
  const auto x_at = [&](int i) { return size_x * i / grid; };
  const auto y_at = [&](int j) { return size_y * j / grid; };
  std::vector<double> top_z(static_cast<std::size_t>((grid + 1) * (grid + 1)));
  for (int j = 0; j <= grid; ++j)
    for (int i = 0; i <= grid; ++i) top_z[static_cast<std::size_t>(j * (grid + 1) + i)] = height(x_at(i), y_at(j));
  const auto top = [&](int i, int j) {
    return Vec3(x_at(i), y_at(j), top_z[static_cast<std::size_t>(j * (grid + 1) + i)]);
  };
  const auto bottom = [&](int i, int j) { return Vec3(x_at(i), y_at(j), 0.0); };

  SoupBuilder builder;
  builder.reserve(static_cast<std::size_t>(4 * grid * grid + 8 * grid));
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i) {
      builder.add_quad(top(i, j), top(i + 1, j), top(i + 1, j + 1), top(i, j + 1));
      builder.add_quad(bottom(i, j), bottom(i, j + 1), bottom(i + 1, j + 1), bottom(i + 1, j));
    }
  for (int k = 0; k < grid; ++k) {
    builder.add_quad(bottom(k, 0), bottom(k + 1, 0), top(k + 1, 0), top(k, 0));                  // y = 0
    builder.add_quad(bottom(grid, k), bottom(grid, k + 1), top(grid, k + 1), top(grid, k));      // x = size
    builder.add_quad(bottom(k + 1, grid), bottom(k, grid), top(k, grid), top(k + 1, grid));      // y = size
    builder.add_quad(bottom(0, k + 1), bottom(0, k), top(0, k), top(0, k + 1));                  // x = 0
  }
  return builder.build(model);
}

namespace {

// The latitude count that brings the quarter sphere's facet count (4 n^2 + 2 n with twice as
// many longitudes as latitudes, so cells are square at the equator) nearest to 'target'.
int latitudes_for(int target_facets) {
  const double n = (-2.0 + std::sqrt(4.0 + 16.0 * std::max(target_facets, 1))) / 8.0;
  return std::max(2, static_cast<int>(std::lround(n)));
}

}  // namespace

TriangleMesh make_box(const Vec3& size) {
  SoupBuilder builder;
  const double x = size.x(), y = size.y(), z = size.z();
  add_hexahedron(builder, {Vec3(0, 0, 0), Vec3(x, 0, 0), Vec3(x, y, 0), Vec3(0, y, 0)},
                 {Vec3(0, 0, z), Vec3(x, 0, z), Vec3(x, y, z), Vec3(0, y, z)});
  return builder.build("box");
}

TriangleMesh make_cylinder(double outer_radius, double inner_radius, double height, int segments) {
  if (segments < 3) throw std::invalid_argument("cylinder needs at least 3 segments");
  if (inner_radius < 0.0 || inner_radius >= outer_radius)
    throw std::invalid_argument("cylinder hole radius must be in [0, outer_radius)");
  std::vector<double> cosines, sines;
  for (int k = 0; k < segments; ++k) {
    const double angle = 2.0 * M_PI * k / segments;
    cosines.push_back(std::cos(angle));
    sines.push_back(std::sin(angle));
  }
  const double c = outer_radius;  // axis position, so the bounding box starts at x = y = 0
  const auto ring = [&](double radius, int k, double z) {
    const std::size_t i = static_cast<std::size_t>(k % segments);
    return Vec3(c + radius * cosines[i], c + radius * sines[i], z);
  };
  SoupBuilder builder;
  for (int k = 0; k < segments; ++k) {
    builder.add_quad(ring(outer_radius, k, 0), ring(outer_radius, k + 1, 0), ring(outer_radius, k + 1, height),
                     ring(outer_radius, k, height));
    if (inner_radius > 0.0) {
      builder.add_quad(ring(inner_radius, k + 1, 0), ring(inner_radius, k, 0), ring(inner_radius, k, height),
                       ring(inner_radius, k + 1, height));
      builder.add_quad(ring(outer_radius, k, height), ring(outer_radius, k + 1, height),
                       ring(inner_radius, k + 1, height), ring(inner_radius, k, height));
      builder.add_quad(ring(outer_radius, k, 0), ring(inner_radius, k, 0), ring(inner_radius, k + 1, 0),
                       ring(outer_radius, k + 1, 0));
    } else {
      builder.add_triangle(Vec3(c, c, height), ring(outer_radius, k, height), ring(outer_radius, k + 1, height));
      builder.add_triangle(Vec3(c, c, 0), ring(outer_radius, k + 1, 0), ring(outer_radius, k, 0));
    }
  }
  return builder.build("cylinder");
}

TriangleMesh make_quarter_sphere(double radius, int target_facets) {
  const int latitudes = latitudes_for(target_facets);
  const int longitudes = 2 * latitudes;
  // Exact values at the ends, so the equator lies on z = 0 and the meridians on y = 0.
  std::vector<double> sin_polar(static_cast<std::size_t>(latitudes) + 1), cos_polar(sin_polar.size());
  for (int i = 0; i <= latitudes; ++i) {
    const double polar = 0.5 * M_PI * i / latitudes;
    sin_polar[static_cast<std::size_t>(i)] = i == latitudes ? 1.0 : std::sin(polar);
    cos_polar[static_cast<std::size_t>(i)] = i == latitudes ? 0.0 : std::cos(polar);
  }
  std::vector<double> sin_azimuth(static_cast<std::size_t>(longitudes) + 1), cos_azimuth(sin_azimuth.size());
  for (int j = 0; j <= longitudes; ++j) {
    const double azimuth = M_PI * j / longitudes;
    sin_azimuth[static_cast<std::size_t>(j)] = (j == 0 || j == longitudes) ? 0.0 : std::sin(azimuth);
    cos_azimuth[static_cast<std::size_t>(j)] = j == 0 ? 1.0 : j == longitudes ? -1.0 : std::cos(azimuth);
  }
  // The sphere's centre sits at (radius, 0, 0) so the bounding box starts at x = y = 0.
  const Vec3 centre(radius, 0.0, 0.0);
  const Vec3 pole(radius, 0.0, radius);
  const auto at = [&](int i, int j) {
    if (i == 0) return pole;
    const double s = sin_polar[static_cast<std::size_t>(i)];
    return Vec3(radius + radius * s * cos_azimuth[static_cast<std::size_t>(j)],
                radius * s * sin_azimuth[static_cast<std::size_t>(j)], radius * cos_polar[static_cast<std::size_t>(i)]);
  };

  SoupBuilder builder;
  builder.reserve(static_cast<std::size_t>(2 * longitudes * latitudes + 2 * latitudes));
  for (int j = 0; j < longitudes; ++j) {
    builder.add_triangle(pole, at(1, j), at(1, j + 1));
    for (int i = 1; i < latitudes; ++i) builder.add_quad(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
    builder.add_triangle(centre, at(latitudes, j + 1), at(latitudes, j));  // flat bottom
  }
  // Flat back (y = 0): a fan from the centre along the meridian at azimuth 0, over the pole and
  // down the meridian at azimuth pi; it shares the diameter edges with the bottom fan.
  std::vector<Vec3> back_outline;
  for (int i = latitudes; i >= 1; --i) back_outline.push_back(at(i, 0));
  back_outline.push_back(pole);
  for (int i = 1; i <= latitudes; ++i) back_outline.push_back(at(i, longitudes));
  for (std::size_t k = 0; k + 1 < back_outline.size(); ++k)
    builder.add_triangle(centre, back_outline[k], back_outline[k + 1]);
  return builder.build("quarter sphere");
}

TriangleMesh make_tilted_box(double size, double low_height, double tilt_deg) {
  const double rise = size * std::tan(tilt_deg * M_PI / 180.0);
  SoupBuilder builder;
  add_hexahedron(builder, {Vec3(0, 0, 0), Vec3(size, 0, 0), Vec3(size, size, 0), Vec3(0, size, 0)},
                 {Vec3(0, 0, low_height), Vec3(size, 0, low_height + rise), Vec3(size, size, low_height + rise),
                  Vec3(0, size, low_height)});
  return builder.build("tilted box");
}

TriangleMesh make_sphere_cap_block(double sphere_radius, double size, double base_height, int grid) {
  const double half = 0.5 * size;
  if (2.0 * half * half >= sphere_radius * sphere_radius)
    throw std::invalid_argument("sphere cap block is wider than its sphere");
  const double corner_height = std::sqrt(sphere_radius * sphere_radius - 2.0 * half * half);
  const auto height = [&](double x, double y) {
    const double dx = x - half, dy = y - half;
    return base_height + std::sqrt(sphere_radius * sphere_radius - dx * dx - dy * dy) - corner_height;
  };
  return make_heightfield_block(size, size, grid, height, "sphere cap block");
}

TriangleMesh make_cone_block(double size, double radius, double slope_deg) {
  const double rise = std::tan(slope_deg * M_PI / 180.0);
  const auto height = [=](double x, double y) {
    return 1.0 + std::max(0.0, radius - std::hypot(x - 0.5 * size, y - 0.5 * size)) * rise;
  };
  return make_heightfield_block(size, size, 48, height, "cone block");
}

TriangleMesh make_cap_block(double size, double corner_deg, double base, bool up) {
  const double sphere = size / std::sqrt(2.0) / std::sin(corner_deg * M_PI / 180.0);
  const double corner = std::sqrt(sphere * sphere - 0.5 * size * size);
  const auto height = [=](double x, double y) {
    const double r2 = (x - 0.5 * size) * (x - 0.5 * size) + (y - 0.5 * size) * (y - 0.5 * size);
    const double cap = std::sqrt(sphere * sphere - r2) - corner;
    return up ? base + cap : base + (sphere - corner) - cap;
  };
  return make_heightfield_block(size, size, 60, height, up ? "dome block" : "bowl block");
}

TriangleMesh make_sincos_waves(double size, double amplitude, double base_height, double wavelength, int grid) {
  if (base_height - amplitude <= 0.0)
    throw std::invalid_argument("sin-cos waves need base_height > amplitude so the block has a bottom");
  const double k = 2.0 * M_PI / wavelength;
  const auto height = [&](double x, double y) { return base_height + amplitude * std::sin(x * k) * std::cos(y * k); };
  return make_heightfield_block(size, size, grid, height, "sin-cos waves");
}

TriangleMesh make_ramp(double angle_deg, double length, double width, double base_height) {
  const double top = base_height + length * std::tan(angle_deg * M_PI / 180.0);
  SoupBuilder builder;
  add_hexahedron(builder, {Vec3(0, 0, 0), Vec3(length, 0, 0), Vec3(length, width, 0), Vec3(0, width, 0)},
                 {Vec3(0, 0, base_height), Vec3(length, 0, top), Vec3(length, width, top), Vec3(0, width, base_height)});
  return builder.build("ramp");
}

FacetSoup to_facet_soup(const TriangleMesh& mesh) {
  FacetSoup soup;
  for (std::size_t f = 0; f < mesh.facet_count(); ++f) {
    soup.facets.push_back({mesh.corner(f, 0).cast<float>(), mesh.corner(f, 1).cast<float>(), mesh.corner(f, 2).cast<float>()});
    soup.normals.push_back(f < mesh.facet_normals.size() ? Vec3f(mesh.facet_normals[f].cast<float>()) : Vec3f::Zero());
  }
  return soup;
}

namespace {

// Appends the facets of 'mesh' moved by 'offset' to 'soup'.
void append_moved(FacetSoup& soup, const TriangleMesh& mesh, const Vec3& offset) {
  const FacetSoup part = to_facet_soup(mesh);
  for (std::size_t f = 0; f < part.facets.size(); ++f) {
    std::array<Vec3f, 3> corners = part.facets[f];
    for (Vec3f& c : corners) c += offset.cast<float>();
    soup.facets.push_back(corners);
    soup.normals.push_back(part.normals[f]);
  }
}

// Builds a mesh of several closed shells; each must stay closed and outward.
TriangleMesh build_shells(const FacetSoup& soup, const std::string& model) {
  MeshReport report;
  TriangleMesh mesh = build_mesh(soup, &report);
  if (!report.watertight() || report.flipped_facets != 0)
    throw std::logic_error(model + " model is not watertight and consistently oriented: " +
                           std::to_string(report.open_edges) + " open edges, " +
                           std::to_string(report.non_manifold_edges) + " non-manifold edges, " +
                           std::to_string(report.flipped_facets) + " flipped facets");
  return mesh;
}

}  // namespace

TriangleMesh make_slope_beside_post(double slope_deg, double size, double base_height, double post_side,
                                    double post_height, double gap) {
  FacetSoup soup;
  append_moved(soup, make_box(Vec3(post_side, post_side, post_height)), Vec3(0.0, 0.5 * (size - post_side), 0.0));
  append_moved(soup, make_tilted_box(size, base_height, slope_deg), Vec3(post_side + gap, 0.0, 0.0));
  return build_shells(soup, "slope beside post");
}

TriangleMesh make_dome_under_roof(double sphere_radius, double size, double base_height, int grid, double gap,
                                  double overhang, double clearance, double roof_thickness) {
  const double half = 0.5 * size;
  const double cap_top = base_height + sphere_radius - std::sqrt(sphere_radius * sphere_radius - 2.0 * half * half);
  const double post_side = 5.0;
  const double roof_bottom = cap_top + clearance;
  const double post_x = size + gap;
  FacetSoup soup;
  append_moved(soup, make_sphere_cap_block(sphere_radius, size, base_height, grid), Vec3::Zero());
  // The post stops inside the roof, so the two shells share no face.
  append_moved(soup, make_box(Vec3(post_side, post_side, roof_bottom + 0.5 * roof_thickness)),
               Vec3(post_x, half - 0.5 * post_side, 0.0));
  append_moved(soup, make_box(Vec3(overhang + gap + post_side, post_side, roof_thickness)),
               Vec3(size - overhang, half - 0.5 * post_side, roof_bottom));
  return build_shells(soup, "dome under roof");
}

TriangleMesh make_dome_under_bridge(double sphere_radius, double size, double base_height, int grid, double gap,
                                    double clearance, double deck_thickness) {
  const double half = 0.5 * size;
  const double cap_top = base_height + sphere_radius - std::sqrt(sphere_radius * sphere_radius - 2.0 * half * half);
  const double post_side = 5.0;
  const double deck_bottom = cap_top + clearance;
  FacetSoup soup;
  append_moved(soup, make_sphere_cap_block(sphere_radius, size, base_height, grid), Vec3::Zero());
  // The posts stop inside the deck, so no two shells share a face.
  for (const double x : {-gap - post_side, size + gap}) {
    append_moved(soup, make_box(Vec3(post_side, post_side, deck_bottom + 0.5 * deck_thickness)),
                 Vec3(x, half - 0.5 * post_side, 0.0));
  }
  append_moved(soup, make_box(Vec3(size + 2.0 * (gap + post_side), post_side, deck_thickness)),
               Vec3(-gap - post_side, half - 0.5 * post_side, deck_bottom));
  return build_shells(soup, "dome under bridge");
}

TriangleMesh make_shells(const std::vector<std::pair<TriangleMesh, Vec3>>& shells, const std::string& model) {
  FacetSoup soup;
  for (const auto& [mesh, offset] : shells) append_moved(soup, mesh, offset);
  return build_shells(soup, model);
}

double quarter_sphere_section_area(double radius, double z) {
  if (z < 0.0 || z > radius) return 0.0;
  return 0.5 * M_PI * (radius * radius - z * z);
}

}  // namespace nps::models
