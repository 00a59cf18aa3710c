// Z contouring, surface-following flow and the nozzle's lift on slopes, judged on the G-code by the independent checker.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "checker/gcode_moves.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "reachability/sliced_part.hpp"
#include "support/mesh_models.hpp"

namespace nps::check {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Sliced {
  std::string gcode;
  Judgement judgement;
  double filament_mm = 0.0;  // E of every extrusion, read back by the checker's reader
  std::string notes;         // the slicer's
};

// Slices 'mesh' with 'config' and judges it; the top error counts every upward facet up to
// 'upward_deg' (the nonplanar angle of the profile would leave the steeper parts out).
Sliced slice_and_measure(const TriangleMesh& mesh, const PrintConfig& config, double upward_deg) {
  const Slicer slicer(config);
  SliceResult result = slicer.plan(mesh);
  std::ostringstream out;
  slicer.write_gcode(result, out);
  Sliced s;
  s.gcode = out.str();
  for (const std::string& note : result.notes) s.notes += "\n    slicer: " + note;
  for (const NonplanarSurface& surface : result.surfaces)
    s.notes += "\n    surface " + std::to_string(surface.id) + ": " + verdict_name(surface.verdict) + ": " + surface.reason;
  TriangleMesh placed = mesh;
  place_part(placed, config);
  CheckOptions options = options_from(config);
  options.surfaces.max_angle_deg = upward_deg;
  s.judgement = judge(placed, s.gcode, options, false);
  for (const Move& m : read_moves(s.gcode, config.extrusion_width_mm).moves)
    if (m.extrusion) s.filament_mm += m.filament_mm;
  return s;
}

// A block whose top rises as a cone of 'slope_deg' to its apex in the middle.
TriangleMesh make_cone_block(double size, double radius, double slope_deg) {
  const double rise = std::tan(slope_deg * kPi / 180.0);
  return models::make_heightfield_block(size, size, 48, [=](double x, double y) {
    const double r = std::hypot(x - 0.5 * size, y - 0.5 * size);
    return 1.0 + std::max(0.0, radius - r) * rise;
  }, "cone block");
}

// A 'size' square block whose whole top is a spherical cap, up (a dome) or down (a bowl), its
// slope 'corner_deg' at the corners; its lowest top point 'base' above the bed.
TriangleMesh make_cap_block(double size, double corner_deg, double base, bool up) {
  const double sphere = size / std::sqrt(2.0) / std::sin(corner_deg * kPi / 180.0);
  const double corner = std::sqrt(sphere * sphere - 0.5 * size * size);
  return models::make_heightfield_block(size, size, 60, [=](double x, double y) {
    const double r2 = (x - 0.5 * size) * (x - 0.5 * size) + (y - 0.5 * size) * (y - 0.5 * size);
    const double cap = std::sqrt(sphere * sphere - r2) - corner;
    return up ? base + cap : base + (sphere - corner) - cap;
  }, up ? "dome block" : "bowl block");
}

struct Part {
  std::string name;
  TriangleMesh mesh;
  bool nonplanar;  // the contoured slice keeps the nonplanar shells (the band beside a post)
};

std::vector<Part> contouring_parts() {
  return {
      {"30 degree ramp", models::make_ramp(30.0, 12.0, 12.0, 1.0), false},
      {"30 degree cone", make_cone_block(16.0, 7.0, 30.0), false},
      {"25 degree dome", models::make_sphere_cap_block(24.0, 14.4, 1.0, 36), false},
      {"band beside a post",
       models::make_shells({{models::make_ramp(6.0, 30.0, 20.0, 1.0), Vec3::Zero()},
                            {models::make_box(Vec3(5.0, 5.0, 10.0)), Vec3(12.0, 7.5, 0.0)}},
                           "ramp with post"),
       true},
  };
}

// The generic printer's own head (its nozzle cone and the URDF links) judges the contoured points.
TEST(ZContouring, HalvesThePlanarTopErrorWithoutCollisionsAndKeepsTheExtrusion) {
  for (const Part& part : contouring_parts()) {
    SCOPED_TRACE(part.name);
    const PrintConfig planar = shipped_profile("generic_marlin", {{"nonplanar_layers", "false"}});
    const PrintConfig contoured = shipped_profile(
        "generic_marlin", {{"nonplanar_layers", part.nonplanar ? "true" : "false"}, {"z_contouring", "true"}});
    const Sliced flat = slice_and_measure(part.mesh, planar, 35.0);
    const Sliced smooth = slice_and_measure(part.mesh, contoured, 35.0);
    std::cout << "[ measured ] " << part.name << ": top error mean planar " << flat.judgement.upward_top.mean_mm
              << " mm, contoured " << smooth.judgement.upward_top.mean_mm << " mm (" << smooth.judgement.upward_top.cells
              << " cells); nozzle path planar " << flat.judgement.upward_path_top.mean_mm << " mm, contoured "
              << smooth.judgement.upward_path_top.mean_mm << " mm; collisions " << smooth.judgement.collisions.size() << "; filament " << flat.filament_mm
              << " -> " << smooth.filament_mm << " mm" << smooth.notes << "\n";
    ASSERT_GT(smooth.judgement.upward_top.cells, 1000u);
    EXPECT_LE(smooth.judgement.upward_top.mean_mm, 0.5 * flat.judgement.upward_top.mean_mm)
        << "mean top error of the contoured slice against the planar one";
    EXPECT_TRUE(smooth.judgement.collisions.empty())
        << smooth.judgement.collisions.size() << " collisions, first: " << smooth.judgement.collisions.front().describe();
    EXPECT_NEAR(smooth.filament_mm, flat.filament_mm, 0.03 * flat.filament_mm) << "total extrusion";
    if (part.nonplanar) {
      // The band the clipped surface leaves beside the post is what contouring adds there.
      const PrintConfig shells_only = shipped_profile("generic_marlin");
      const Sliced shells = slice_and_measure(part.mesh, shells_only, 35.0);
      std::cout << "[ measured ] " << part.name << ": nonplanar shells alone " << shells.judgement.upward_top.mean_mm
                << " mm\n";
      EXPECT_LT(smooth.judgement.upward_top.mean_mm, 0.8 * shells.judgement.upward_top.mean_mm)
          << "contouring the band beside the post against the clipped nonplanar shells alone";
    }
  }
}

// Per nonplanar shell (surface, depth), the filament its extrusions push, in mm3.
std::map<std::pair<int, double>, double> shell_volumes(const std::string& gcode, const PrintConfig& config) {
  const double filament_area = kPi * 0.25 * config.filament_diameter_mm * config.filament_diameter_mm;
  std::map<std::pair<int, double>, double> volumes;
  for (const Move& m : read_moves(gcode, config.extrusion_width_mm).moves)
    if (m.extrusion && m.surface >= 0) volumes[{m.surface, m.depth_mm}] += m.filament_mm * filament_area;
  return volumes;
}

// A shell is the surface lowered by its depth, one layer thick along z: over the part's top
// (the whole square here), area x thickness is size^2 x layer height.
TEST(SurfaceFlow, ShellVolumeOfConvexAndConcaveTopsIsAreaTimesThickness) {
  const double size = 20.0, layer = 0.2;
  for (bool up : {true, false}) {
    SCOPED_TRACE(up ? "dome" : "bowl");
    const TriangleMesh mesh = make_cap_block(size, 35.0, 3.0, up);
    double error_with = 0.0, error_without = 0.0;
    for (bool correction : {true, false}) {
      const PrintConfig config = shipped_profile(
          "ultimaker2_nozzle_only", {{"nonplanar_max_angle_deg", "36"}, {"layer_height_mm", "0.2"}, {"collision_model", "cone"},
                                     {"surface_flow_correction", correction ? "true" : "false"}});
      const Sliced s = slice_and_measure(mesh, config, 36.0);
      const auto volumes = shell_volumes(s.gcode, config);
      ASSERT_EQ(volumes.size(), 3u) << "one surface with its three shells";
      const double expected = size * size * layer;
      for (const auto& [shell, volume] : volumes) {
        const double error = volume / expected - 1.0;
        std::cout << "[ measured ] " << (up ? "dome" : "bowl") << (correction ? " with" : " without")
                  << " the correction: shell at depth " << shell.second << ": " << volume << " mm3 against "
                  << expected << " (" << 100.0 * error << " %)" << s.notes << "\n";
        double& worst = correction ? error_with : error_without;
        if (std::abs(error) > std::abs(worst)) worst = error;
      }
    }
    EXPECT_LE(std::abs(error_with), 0.02) << "volume per shell with the correction against area x thickness";
    EXPECT_GT(std::abs(error_without), 0.02) << "the 3D-length flow must miss by more, or this test proves nothing";
  }
}

}  // namespace
}  // namespace nps::check
