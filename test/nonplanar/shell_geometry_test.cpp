// Tests of where the nonplanar shells lie: on the mesh surface, their depth below it, their slopes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "support/mesh_models.hpp"
#include "reachability/sliced_part.hpp"

namespace nps {
namespace {

// The part as the slicer places it, so heights can be read off its own triangles.
TriangleMesh placed(TriangleMesh mesh, const PrintConfig& c) {
  place_part(mesh, c);
  return mesh;
}

// Vertical ray cast onto the upward facets of a mesh no steeper than a limit.
class UpwardFacets {
 public:
  UpwardFacets(const TriangleMesh& mesh, double max_angle_deg) : mesh_(mesh) {
    const double min_nz = std::cos(max_angle_deg * M_PI / 180.0) - 1e-9;
    for (std::size_t f = 0; f < mesh.facet_count(); ++f)
      if (mesh.facet_normals[f].z() >= min_nz) facets_.push_back(f);
  }
  // The highest facet z above or below 'xy' (NaN when no facet covers it).
  double top_at(const Vec2& xy) const {
    double best = -INFINITY;
    for (std::size_t f : facets_) {
      const Vec3 a = mesh_.corner(f, 0), b = mesh_.corner(f, 1), c = mesh_.corner(f, 2);
      const auto cross = [](const Vec3& o, const Vec3& u, const Vec2& v) {
        return (u.x() - o.x()) * (v.y() - o.y()) - (u.y() - o.y()) * (v.x() - o.x());
      };
      const double full = cross(a, b, c.head<2>());
      if (std::abs(full) < 1e-12) continue;
      const double l0 = cross(b, c, xy) / full, l1 = cross(c, a, xy) / full, l2 = cross(a, b, xy) / full;
      const double eps = 1e-4;  // barycentric: micrometres on these facet sizes
      if (l0 < -eps || l1 < -eps || l2 < -eps) continue;
      best = std::max(best, l0 * a.z() + l1 * b.z() + l2 * c.z());
    }
    return best > -INFINITY ? best : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  const TriangleMesh& mesh_;
  std::vector<std::size_t> facets_;
};

struct ShellDeviation {
  double worst_mm = 0.0;   // largest |expected depth - measured depth|
  std::size_t points = 0;  // points checked
  std::size_t uncovered = 0;
  std::string worst_where;
};

// Measures how far every point (and, with 'midpoints', every segment middle) of the nonplanar
// paths lies from the surface lowered by its shell's depth. One surface per model: the home
// layer is the highest layer with nonplanar paths and shell s is homed s layers lower.
ShellDeviation shell_deviation(const SliceResult& result, const TriangleMesh& mesh, const PrintConfig& c,
                               bool midpoints) {
  const UpwardFacets top(mesh, c.nonplanar_max_angle_deg);
  int home = -1;
  for (const LayerToolpaths& layer : result.toolpaths)
    for (const ExtrusionPath& path : layer.paths)
      if (path.nonplanar) home = std::max(home, layer.index);
  ShellDeviation d;
  for (const LayerToolpaths& layer : result.toolpaths) {
    const double depth = (home - layer.index) * c.layer_height_mm;
    for (const ExtrusionPath& path : layer.paths) {
      if (!path.nonplanar) continue;
      std::vector<Vec3> points = path.points;
      if (midpoints)
        for (std::size_t i = 1; i < path.points.size(); ++i) points.push_back(0.5 * (path.points[i - 1] + path.points[i]));
      for (const Vec3& p : points) {
        const double surface = top.top_at(p.head<2>());
        ++d.points;
        if (std::isnan(surface)) {
          ++d.uncovered;
          continue;
        }
        const double off = std::abs(surface - depth - p.z());
        if (off > d.worst_mm) {
          d.worst_mm = off;
          std::ostringstream where;
          where << "(" << p.x() << ", " << p.y() << ", " << p.z() << ") in layer " << layer.index << ", expected z "
                << surface - depth << " (surface " << surface << " minus depth " << depth << ")";
          d.worst_where = where.str();
        }
      }
    }
  }
  return d;
}

struct ModelCase {
  std::string name;
  TriangleMesh mesh;
  PrintConfig config;
};

std::vector<ModelCase> surface_models() {
  std::vector<ModelCase> cases;
  PrintConfig plain;
  cases.push_back({"5 degree box", models::make_tilted_box(40.0, 5.0, 5.0), plain});
  // The default E3D head's heater block (3 mm up, 12 mm out) meets a 15 degree slope rising
  // over 20 mm; the nozzle alone does not.
  PrintConfig nozzle_only;
  nozzle_only.collision_model = CollisionModel::Cone;
  nozzle_only.printhead_cone_angle_deg = 45.0;
  nozzle_only.printhead_cone_height_mm = 7.5;
  cases.push_back({"15 degree ramp", models::make_ramp(15.0, 20.0, 20.0, 2.0), nozzle_only});
  cases.push_back({"sphere cap block", models::make_sphere_cap_block(60.0, 30.0, 4.0, 30), plain});
  cases.push_back({"sin-cos waves", models::make_sincos_waves(40.0, 2.0, 5.0, 40.0, 40), plain});
  cases.push_back({"quarter sphere", models::make_quarter_sphere(20.0, 3800), plain});
  PrintConfig turned;
  turned.scale = 0.75;
  turned.rotation_deg = {0.0, 0.0, 30.0};
  cases.push_back({"scaled, turned 5 degree box", models::make_tilted_box(40.0, 5.0, 5.0), turned});
  PrintConfig moved;
  moved.center_on_bed = false;
  moved.translation_mm = {50.0, 60.0, 0.0};
  cases.push_back({"5 degree box moved", models::make_tilted_box(40.0, 5.0, 5.0), moved});
  return cases;
}

TEST(NonplanarShellGeometry, EveryShellPointLiesItsShellDepthBelowTheMeshSurface) {
  for (const ModelCase& m : surface_models()) {
    SCOPED_TRACE(m.name);
    const TriangleMesh mesh = placed(m.mesh, m.config);
    const SliceResult result = Slicer(m.config).plan(m.mesh);
    EXPECT_NEAR(mesh.bounds().min.x(), result.part_bounds.min.x(), 1e-9) << "test placement differs from the slicer's";
    const ShellDeviation d = shell_deviation(result, mesh, m.config, false);
    ASSERT_GT(d.points, 0u) << "no nonplanar point printed on the " << m.name;
    EXPECT_EQ(d.uncovered, 0u) << "points outside every qualifying facet, of " << d.points;
    EXPECT_LE(d.worst_mm, 0.01) << "worst point " << d.worst_where;
  }
}

TEST(NonplanarShellGeometry, ShellSegmentsFollowTheSurfaceBetweenTheirPoints) {
  for (const ModelCase& m : surface_models()) {
    SCOPED_TRACE(m.name);
    const TriangleMesh mesh = placed(m.mesh, m.config);
    const SliceResult result = Slicer(m.config).plan(m.mesh);
    const ShellDeviation d = shell_deviation(result, mesh, m.config, true);
    EXPECT_LE(d.worst_mm, 0.01) << "a segment middle leaves the surface: " << d.worst_where;
  }
}

TEST(NonplanarShellGeometry, TopShellIsTopSolidInfillAndLowerShellsAreSolidInfill) {
  PrintConfig config;
  const SliceResult result = Slicer(config).plan(models::make_tilted_box(40.0, 5.0, 5.0));
  std::vector<int> layers;
  for (const LayerToolpaths& layer : result.toolpaths)
    for (const ExtrusionPath& path : layer.paths)
      if (path.nonplanar && (layers.empty() || layers.back() != layer.index)) layers.push_back(layer.index);
  ASSERT_EQ(static_cast<int>(layers.size()), config.top_solid_layers) << "one layer per shell";
  for (std::size_t k = 1; k < layers.size(); ++k) EXPECT_EQ(layers[k], layers[k - 1] + 1) << "shells on consecutive layers";
  const int home = layers.back();
  for (const LayerToolpaths& layer : result.toolpaths) {
    int top = 0, solid = 0, walls = 0;
    for (const ExtrusionPath& path : layer.paths) {
      if (!path.nonplanar) continue;
      top += path.role == ExtrusionRole::TopSolidInfill;
      solid += path.role == ExtrusionRole::SolidInfill;
      walls += path.role == ExtrusionRole::Perimeter || path.role == ExtrusionRole::ExternalPerimeter;
    }
    if (top + solid + walls == 0) continue;
    EXPECT_GT(walls, 0) << "shell at layer " << layer.index << " has no perimeters";
    if (layer.index == home) {
      EXPECT_GT(top, 0) << "the top shell prints top solid infill";
      EXPECT_EQ(solid, 0);
    } else {
      EXPECT_EQ(top, 0) << "shell at layer " << layer.index << " is below the top";
      EXPECT_GT(solid, 0);
    }
  }
}

// Extrusion moves of 'gcode' longer than 0.2 mm in XY (shorter ones are dominated by the
// 1 um rounding of the coordinates) and their steepest angle.
double steepest_extrusion_deg(const std::string& gcode, std::string& where) {
  double steepest = 0.0;
  for (const GcodeMove& m : read_gcode_text(gcode).moves) {
    if (!m.is_extrusion) continue;
    const double xy = (m.to - m.from).head<2>().norm(), dz = std::abs(m.to.z() - m.from.z());
    const double angle = xy > 1e-9 ? std::atan2(dz, xy) * 180.0 / M_PI : (dz > 1e-3 ? 90.0 : 0.0);
    if ((xy >= 0.2 || angle == 90.0) && angle > steepest) {
      steepest = angle;
      where = "line " + std::to_string(m.line);
    }
  }
  return steepest;
}

TEST(NonplanarShellGeometry, RampsUpToTheLimitPrintNonplanarAndSteeperOnesPlanar) {
  // The angle limit alone: the cone head (8 deg over 50 mm, the part's own projection set
  // aside as in the thesis). The real E3D head of the default URDF hits 15 and 20 degree
  // ramps with its heater block, as it would on the printer.
  PrintConfig config;  // nonplanar_max_angle_deg = 20
  config.collision_model = CollisionModel::Cone;
  // Z contouring follows any slope within a layer's slab: the limit is the shells' alone.
  config.z_contouring = false;
  for (int angle = 5; angle <= 40; angle += 5) {
    SCOPED_TRACE("ramp of " + std::to_string(angle) + " degrees");
    const Slicer slicer(config);
    SliceResult result = slicer.plan(models::make_ramp(angle, 20.0, 20.0, 2.0));
    std::size_t nonplanar = 0;
    for (const LayerToolpaths& layer : result.toolpaths)
      for (const ExtrusionPath& path : layer.paths) nonplanar += path.nonplanar;
    const bool accepted = !result.surfaces.empty() && result.surfaces[0].verdict == SurfaceVerdict::Accepted;
    if (angle <= 20) {
      EXPECT_TRUE(accepted) << (result.surfaces.empty() ? "no candidate" : result.surfaces[0].reason);
      EXPECT_GT(nonplanar, 0u) << "expected the top printed nonplanar";
    } else {
      EXPECT_EQ(nonplanar, 0u) << "expected a planar print above the 20 degree limit";
    }
    std::ostringstream out;
    check::write_checked_gcode(slicer, result, out);
    std::string where;
    const double steepest = steepest_extrusion_deg(out.str(), where);
    EXPECT_LE(steepest, config.nonplanar_max_angle_deg + 0.5) << "steepest extrusion move at " << where;
  }
}

}  // namespace
}  // namespace nps
