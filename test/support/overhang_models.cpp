// Builds the overhang test meshes (T, sphere, leaning block, bridge on pillars) as closed outward meshes.
#include "support/overhang_models.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "support/mesh_models.hpp"

namespace nps::models {
namespace {

void add_triangle(FacetSoup& soup, const Vec3& a, const Vec3& b, const Vec3& c) {
  soup.facets.push_back({a.cast<float>(), b.cast<float>(), c.cast<float>()});
  soup.normals.push_back((b - a).cross(c - a).normalized().cast<float>());
}

void add_quad(FacetSoup& soup, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  add_triangle(soup, a, b, c);
  add_triangle(soup, a, c, d);
}

TriangleMesh build_checked(const FacetSoup& soup, const std::string& model) {
  MeshReport report;
  TriangleMesh mesh = build_mesh(soup, &report);
  if (!report.watertight() || report.flipped_facets != 0 || report.repairs.size() > 0)
    throw std::logic_error(model + " model is not a clean closed outward mesh: " + std::to_string(report.open_edges) +
                           " open edges, " + std::to_string(report.flipped_facets) + " flipped facets");
  return mesh;
}

}  // namespace

TriangleMesh make_t_part(double column, double column_height, double cap, double cap_height) {
  const double inset = 0.5 * (cap - column);
  // The column reaches into the cap, so the two shells share no face (the slicer unions them).
  return make_shells({{make_box(Vec3(column, column, column_height + 0.5 * cap_height)), Vec3(inset, inset, 0.0)},
                      {make_box(Vec3(cap, cap, cap_height)), Vec3(0.0, 0.0, column_height)}},
                     "T part");
}

TriangleMesh make_sphere(double radius, int latitudes) {
  if (latitudes < 3) throw std::invalid_argument("sphere needs at least 3 latitudes");
  const int longitudes = 2 * latitudes;
  const auto at = [&](int i, int j) {
    if (i == 0) return Vec3(radius, radius, 0.0);
    if (i == latitudes) return Vec3(radius, radius, 2.0 * radius);
    const double theta = M_PI * i / latitudes, phi = 2.0 * M_PI * (j % longitudes) / longitudes;
    return Vec3(radius + radius * std::sin(theta) * std::cos(phi), radius + radius * std::sin(theta) * std::sin(phi),
                radius - radius * std::cos(theta));
  };
  FacetSoup soup;
  for (int i = 0; i < latitudes; ++i)
    for (int j = 0; j < longitudes; ++j) {
      // Seen from outside, rising latitude then longitude turns counter-clockwise.
      if (i == 0) {
        add_triangle(soup, at(0, 0), at(1, j + 1), at(1, j));
      } else if (i == latitudes - 1) {
        add_triangle(soup, at(i, j), at(i, j + 1), at(latitudes, 0));
      } else {
        add_quad(soup, at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
      }
    }
  return build_checked(soup, "sphere");
}

TriangleMesh make_leaning_block(double base, double depth, double height, double lean_deg) {
  const double top = base + height * std::tan(lean_deg * M_PI / 180.0);
  const std::array<Vec3, 4> b = {Vec3(0, 0, 0), Vec3(base, 0, 0), Vec3(base, depth, 0), Vec3(0, depth, 0)};
  const std::array<Vec3, 4> t = {Vec3(0, 0, height), Vec3(top, 0, height), Vec3(top, depth, height), Vec3(0, depth, height)};
  FacetSoup soup;
  add_quad(soup, b[0], b[3], b[2], b[1]);
  add_quad(soup, t[0], t[1], t[2], t[3]);
  for (std::size_t k = 0; k < 4; ++k) add_quad(soup, b[k], b[(k + 1) % 4], t[(k + 1) % 4], t[k]);
  return build_checked(soup, "leaning block");
}

TriangleMesh make_bridge_on_pillars(double pillar, double depth, double height, double span, double deck_thickness) {
  const TriangleMesh post = make_box(Vec3(pillar, depth, height + 0.5 * deck_thickness));
  return make_shells({{post, Vec3::Zero()},
                      {post, Vec3(pillar + span, 0.0, 0.0)},
                      {make_box(Vec3(2.0 * pillar + span, depth, deck_thickness)), Vec3(0.0, 0.0, height)}},
                     "bridge on pillars");
}

}  // namespace nps::models
