// Z contouring, surface-following flow and the nozzle's lift on slopes, judged on the G-code by the independent checker.
#include <gtest/gtest.h>

#include <algorithm>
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
  std::string notes;         // the slicer's verdicts on the candidate surfaces
};

// Slices 'mesh' with 'config' and judges it; the top error counts every upward facet up to
// 'upward_deg' (the nonplanar angle of the profile would leave the steeper parts out).
Sliced slice_and_measure(const TriangleMesh& mesh, const PrintConfig& config, double upward_deg) {
  CheckOptions options = options_from(config);
  options.surfaces.max_angle_deg = upward_deg;
  SlicedPart part = slice_and_judge(mesh, config, false, options);
  Sliced s;
  s.gcode = std::move(part.gcode);
  s.judgement = std::move(part.judgement);
  s.notes = std::move(part.slicer_report);
  for (const Move& m : read_moves(s.gcode, config.extrusion_width_mm).moves)
    if (m.extrusion) s.filament_mm += m.filament_mm;
  return s;
}

struct Part {
  std::string name;
  TriangleMesh mesh;
  bool nonplanar;  // the contoured slice keeps the nonplanar shells (the band beside a post)
};

std::vector<Part> contouring_parts() {
  return {
      {"30 degree ramp", models::make_ramp(30.0, 12.0, 12.0, 1.0), false},
      {"30 degree cone", models::make_cone_block(16.0, 7.0, 30.0), false},
      {"25 degree dome", models::make_sphere_cap_block(24.0, 14.4, 1.0, 36), false},
      {"band beside a post",
       models::make_shells({{models::make_ramp(6.0, 30.0, 20.0, 1.0), Vec3::Zero()},
                            {models::make_box(Vec3(5.0, 5.0, 10.0)), Vec3(12.0, 7.5, 0.0)}},
                           "ramp with post"),
       true},
  };
}

// The generic printer's own head (its nozzle cone and the URDF links) judges the contoured
// points. The top error is the checker's nozzle path against the model's top on the upward
// area (facets up to 35 degrees): the height field of its flat beads holds width/4 * tan(slope)
// more on any slope however exact the path (0.065 mm at 30 degrees, more than the 0.2 mm
// layers' steps leave), so it is printed for the record only.
TEST(ZContouring, HalvesThePlanarTopErrorWithoutCollisionsAndKeepsTheExtrusion) {
  for (const Part& part : contouring_parts()) {
    SCOPED_TRACE(part.name);
    const PrintConfig planar = shipped_profile("generic_marlin", {{"nonplanar_layers", "false"}, {"z_contouring", "false"}});
    const PrintConfig contoured = shipped_profile(
        "generic_marlin", {{"nonplanar_layers", part.nonplanar ? "true" : "false"}, {"z_contouring", "true"}});
    const Sliced flat = slice_and_measure(part.mesh, planar, 35.0);
    const Sliced smooth = slice_and_measure(part.mesh, contoured, 35.0);
    const Judgement& f = flat.judgement;
    const Judgement& c = smooth.judgement;
    std::cout << "[ measured ] " << part.name << ": top error (nozzle path) mean planar " << f.upward_path_top.mean_mm
              << " mm, contoured " << c.upward_path_top.mean_mm << " mm (" << c.upward_path_top.cells
              << " samples); bead height field planar " << f.upward_top.mean_mm << " mm, contoured "
              << c.upward_top.mean_mm << " mm; collisions " << c.collisions.size() << "; filament " << flat.filament_mm
              << " -> " << smooth.filament_mm << " mm" << smooth.notes << "\n";
    ASSERT_GT(c.upward_path_top.cells, 1000u);
    EXPECT_LE(c.upward_path_top.mean_mm, 0.5 * f.upward_path_top.mean_mm)
        << "mean top error of the contoured slice against the planar one";
    EXPECT_TRUE(c.collisions.empty()) << c.collisions.size() << " collisions, first: " << c.collisions.front().describe();
    if (!part.nonplanar) {
      EXPECT_NEAR(smooth.filament_mm, flat.filament_mm, 0.03 * flat.filament_mm) << "total extrusion";
    } else {
      // The band the clipped surface leaves beside the post is what contouring adds there. The
      // extrusion is held against the same nonplanar slice uncontoured (the stack itself prints
      // more than the planar slice: solid under the walls stepping up beneath it).
      const Sliced shells = slice_and_measure(part.mesh, shipped_profile("generic_marlin", {{"z_contouring", "false"}}), 35.0);
      std::cout << "[ measured ] " << part.name << ": nonplanar shells alone " << shells.judgement.upward_path_top.mean_mm
                << " mm, filament " << shells.filament_mm << " mm" << shells.notes << "\n";
      EXPECT_NEAR(smooth.filament_mm, shells.filament_mm, 0.03 * shells.filament_mm) << "total extrusion";
      ASSERT_NE(shells.notes.find("clipped"), std::string::npos) << "the post must clip the surface" << shells.notes;
      EXPECT_LT(c.upward_path_top.mean_mm, 0.5 * shells.judgement.upward_path_top.mean_mm)
          << "contouring the band beside the post against the clipped nonplanar shells alone";
    }
  }
}

// Flow of the contoured moves against the bead they lay: from the layer below (the layer's Z
// minus its height, as the G-code comments say) up to the nozzle, so a point moved down half a
// layer extrudes half a bead and one moved up half a layer one and a half. The planar moves of
// the same role and width give the flow per mm of a full bead.
struct BeadFlow {
  std::size_t contoured = 0;    // moves with an end off their layer's plane
  double filament_mm = 0.0;     // what they extrude
  double off_bead_mm = 0.0;     // sum of |extruded - planar rate x XY length x bead / layer height|
  double off_planar_mm = 0.0;   // the same against the planar rate alone (a flow blind to the bead)
};

BeadFlow judge_bead_flow(const std::string& gcode, double default_width_mm) {
  const MoveList list = read_moves(gcode, default_width_mm);
  const auto key = [](const Move& m) { return std::make_pair(m.role, std::lround(m.width_mm * 1000.0)); };
  const auto on_plane = [](const Move& m, const Vec3& p) { return std::abs(p.z() - m.layer_z_mm) < 1e-4; };
  std::map<std::pair<int, long>, std::vector<double>> rates;
  for (const Move& m : list.moves) {
    const double xy = (m.to - m.from).head<2>().norm();
    if (m.extrusion && m.surface < 0 && xy >= 1.0 && on_plane(m, m.from) && on_plane(m, m.to))
      rates[key(m)].push_back(m.filament_mm / xy);
  }
  BeadFlow flow;
  for (const Move& m : list.moves) {
    if (!m.extrusion || m.surface >= 0 || (on_plane(m, m.from) && on_plane(m, m.to))) continue;
    auto found = rates.find(key(m));
    if (found == rates.end() || m.layer_height_mm <= 0.0) continue;
    std::vector<double>& r = found->second;
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    const double rate = r[r.size() / 2] * (m.to - m.from).head<2>().norm();
    const double bead = 0.5 * (m.from.z() + m.to.z()) - (m.layer_z_mm - m.layer_height_mm);
    ++flow.contoured;
    flow.filament_mm += m.filament_mm;
    flow.off_bead_mm += std::abs(m.filament_mm - rate * bead / m.layer_height_mm);
    flow.off_planar_mm += std::abs(m.filament_mm - rate);
  }
  return flow;
}

TEST(ZContouring, ContouredMovesExtrudeTheBeadUnderTheNozzle) {
  for (const Part& part : contouring_parts()) {
    if (part.nonplanar) continue;
    SCOPED_TRACE(part.name);
    const PrintConfig config = shipped_profile("generic_marlin", {{"nonplanar_layers", "false"}, {"z_contouring", "true"}});
    const Sliced s = slice_and_measure(part.mesh, config, 35.0);
    const BeadFlow flow = judge_bead_flow(s.gcode, config.extrusion_width_mm);
    std::cout << "[ measured ] " << part.name << ": " << flow.contoured << " contoured moves extrude " << flow.filament_mm
              << " mm of filament, off the bead's flow by " << 100.0 * flow.off_bead_mm / flow.filament_mm
              << " %, off the planar flow by " << 100.0 * flow.off_planar_mm / flow.filament_mm << " %\n";
    ASSERT_GT(flow.contoured, 100u) << "contouring must move the top paths of this part";
    EXPECT_LE(flow.off_bead_mm, 0.01 * flow.filament_mm) << "flow of the contoured moves against their beads";
    EXPECT_GT(flow.off_planar_mm, 0.1 * flow.filament_mm)
        << "the beads must differ from a layer's height, or this test cannot tell a flow blind to them";
  }
}

struct ShellMeasure {
  double volume_mm3 = 0.0;  // filament pushed by its extrusions
  double area_mm2 = 0.0;    // seen from above: cells of 0.05 mm within half a bead width of its paths
};

// Per nonplanar shell (surface, depth) of 'gcode', what it extrudes and the area its beads cover.
std::map<std::pair<int, double>, ShellMeasure> measure_shells(const std::string& gcode, const PrintConfig& config) {
  const double filament_area = kPi * 0.25 * config.filament_diameter_mm * config.filament_diameter_mm;
  const double cell = 0.05;
  std::map<std::pair<int, double>, std::vector<const Move*>> by_shell;
  const MoveList list = read_moves(gcode, config.extrusion_width_mm);
  for (const Move& m : list.moves)
    if (m.extrusion && m.surface >= 0) by_shell[{m.surface, m.depth_mm}].push_back(&m);
  std::map<std::pair<int, double>, ShellMeasure> out;
  for (const auto& [shell, moves] : by_shell) {
    Vec2 lo = Vec2::Constant(1e9), hi = Vec2::Constant(-1e9);
    for (const Move* m : moves) {
      lo = lo.cwiseMin(m->from.head<2>().cwiseMin(m->to.head<2>()) - Vec2::Constant(m->width_mm));
      hi = hi.cwiseMax(m->from.head<2>().cwiseMax(m->to.head<2>()) + Vec2::Constant(m->width_mm));
    }
    const int nx = static_cast<int>((hi.x() - lo.x()) / cell) + 1, ny = static_cast<int>((hi.y() - lo.y()) / cell) + 1;
    std::vector<char> covered(static_cast<std::size_t>(nx) * ny, 0);
    ShellMeasure& measure = out[shell];
    for (const Move* m : moves) {
      measure.volume_mm3 += m->filament_mm * filament_area;
      const Vec2 a = m->from.head<2>(), d = m->to.head<2>() - a;
      const double r = 0.5 * m->width_mm, len2 = d.squaredNorm();
      const Vec2 box_lo = a.cwiseMin(a + d) - Vec2::Constant(r), box_hi = a.cwiseMax(a + d) + Vec2::Constant(r);
      for (int iy = static_cast<int>((box_lo.y() - lo.y()) / cell); iy <= static_cast<int>((box_hi.y() - lo.y()) / cell); ++iy)
        for (int ix = static_cast<int>((box_lo.x() - lo.x()) / cell); ix <= static_cast<int>((box_hi.x() - lo.x()) / cell); ++ix) {
          const Vec2 c = lo + Vec2(ix + 0.5, iy + 0.5) * cell;
          const double t = len2 > 0.0 ? std::clamp((c - a).dot(d) / len2, 0.0, 1.0) : 0.0;
          if ((a + t * d - c).squaredNorm() <= r * r) covered[static_cast<std::size_t>(iy) * nx + ix] = 1;
        }
    }
    for (char c : covered) measure.area_mm2 += c ? cell * cell : 0.0;
  }
  return out;
}

// A shell is the surface lowered by its depth, one layer thick along z, so what it fills is its
// area seen from above times the layer height, whatever the curvature. The domes and bowls here
// are 45 degrees steep at their corners, under a needle of a head that reaches all of them.
TEST(SurfaceFlow, ShellVolumeOfConvexAndConcaveTopsIsAreaTimesThickness) {
  const double size = 20.0, layer = 0.2;
  for (bool up : {true, false}) {
    SCOPED_TRACE(up ? "dome" : "bowl");
    const TriangleMesh mesh = models::make_cap_block(size, 45.0, 3.0, up);
    double error_with = 0.0, error_without = 1.0;
    for (bool correction : {true, false}) {
      const PrintConfig config = shipped_profile(
          "ultimaker2_nozzle_only", {{"nonplanar_max_angle_deg", "46"}, {"layer_height_mm", "0.2"}, {"collision_model", "cone"},
                                     {"printhead_cone_angle_deg", "80"}, {"printhead_cone_height_mm", "1"},
                                     {"surface_flow_correction", correction ? "true" : "false"}});
      const Sliced s = slice_and_measure(mesh, config, 46.0);
      const auto shells = measure_shells(s.gcode, config);
      ASSERT_EQ(shells.size(), 3u) << "one surface with its three shells" << s.notes;
      for (const auto& [shell, measure] : shells) {
        const double expected = measure.area_mm2 * layer;
        const double error = measure.volume_mm3 / expected - 1.0;
        std::cout << "[ measured ] " << (up ? "dome" : "bowl") << (correction ? " with" : " without")
                  << " the correction: shell at depth " << shell.second << ": " << measure.volume_mm3 << " mm3 over "
                  << measure.area_mm2 << " mm2 (" << 100.0 * error << " % off area x thickness)\n";
        if (correction) error_with = std::max(error_with, std::abs(error));
        if (!correction) error_without = std::min(error_without, std::abs(error));
      }
    }
    EXPECT_LE(error_with, 0.02) << "worst shell with the correction, against area x thickness";
    EXPECT_GT(error_without, 0.02) << "best shell without it: the 3D-length flow must miss, or this test proves nothing";
  }
}

// Jin et al. 2017: on a slope along the path the nozzle rides D/2 * sin(slope) higher, D the flat
// of its tip, and the bead (so the flow) stays as it was. A 15 degree ramp z = base + x tan(15)
// printed nonplanar; every long move of the top shell is judged at its middle.
TEST(NozzleSlopeCompensation, RaisesTheNozzleByHalfTheTipTimesTheSlopeAndKeepsTheFlow) {
  const double slope_deg = 15.0, base = 1.0, tip = 0.8;
  const TriangleMesh mesh = models::make_ramp(slope_deg, 20.0, 15.0, base);
  const double rise = std::tan(slope_deg * kPi / 180.0);
  std::map<bool, double> top_filament;
  for (bool compensate : {false, true}) {
    SCOPED_TRACE(compensate ? "compensated" : "not compensated");
    const PrintConfig config = shipped_profile(
        "ultimaker2_nozzle_only", {{"collision_model", "cone"}, {"nozzle_tip_diameter_mm", "0.8"},
                                   {"nozzle_slope_compensation", compensate ? "true" : "false"}});
    const Sliced s = slice_and_measure(mesh, config, 20.0);
    TriangleMesh placed = mesh;
    place_part(placed, config);
    const double x0 = placed.bounds().min.x();  // where the ramp starts rising
    double lift_sum = 0.0, expected_sum = 0.0;
    std::size_t judged = 0;
    for (const Move& m : read_moves(s.gcode, config.extrusion_width_mm).moves) {
      if (!m.extrusion || m.surface < 0 || m.depth_mm > 1e-9) continue;
      top_filament[compensate] += m.filament_mm;
      const Vec3 d = m.to - m.from;
      if (d.head<2>().norm() < 1.0) continue;
      const Vec3 middle = 0.5 * (m.from + m.to);
      const double model = base + (middle.x() - x0) * rise;
      // The ramp's slope along the move: its rise per mm of the move's direction.
      const double along = std::atan(std::abs(rise * d.x()) / d.head<2>().norm());
      const double expected = compensate ? 0.5 * tip * std::sin(along) : 0.0;
      const double lift = middle.z() - model;
      EXPECT_GE(lift, expected - 0.003) << "line " << m.line << ": the tip would cut into the bead";
      EXPECT_LE(lift, (compensate ? 0.5 * tip * std::sin(slope_deg * kPi / 180.0) : 0.0) + 0.003)
          << "line " << m.line << ": higher than the steepest slope asks";
      lift_sum += lift;
      expected_sum += expected;
      ++judged;
    }
    ASSERT_GT(judged, 50u);
    std::cout << "[ measured ] 15 degree ramp, " << (compensate ? "compensated" : "not compensated") << ": mean lift "
              << lift_sum / judged << " mm at " << judged << " move middles, expected " << expected_sum / judged
              << " mm; top shell filament " << top_filament[compensate] << " mm\n";
    if (compensate) EXPECT_NEAR(lift_sum / judged, expected_sum / judged, 0.1 * expected_sum / judged);
  }
  EXPECT_NEAR(top_filament[true], top_filament[false], 0.005 * top_filament[false])
      << "the bead stays as it was: the lifted nozzle extrudes what the unlifted one does";
}

}  // namespace
}  // namespace nps::check
