// Support judged by replaying the written G-code: walls rest on something, the gaps hold, no collision.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "checker/bead_support.hpp"
#include "checker/gcode_replay.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "reachability/sliced_part.hpp"
#include "support/mesh_models.hpp"
#include "support/overhang_models.hpp"

namespace nps {
namespace {

struct Printed {
  SliceResult result;
  std::string gcode;
  check::MoveList moves;
  check::BeadSupportReport beads;
};

PrintConfig config_with(const std::string& support, bool nonplanar = false) {
  PrintConfig c = check::shipped_profile("generic_marlin", {{"support", support}, {"skirts", "0"}});
  c.nonplanar_layers = nonplanar;
  return c;
}

Printed print(const TriangleMesh& mesh, const PrintConfig& config) {
  Printed p;
  const Slicer slicer(config);
  p.result = slicer.plan(mesh);
  std::ostringstream out;
  check::write_checked_gcode(slicer, p.result, out);
  p.gcode = out.str();
  p.moves = check::read_moves(p.gcode, config.extrusion_width_mm);
  check::BeadSupportOptions o;
  o.layer_height_mm = config.layer_height_mm;
  o.first_layer_height_mm = config.first_layer_height_mm;
  o.z_distance_mm = config.support_z_distance_mm;
  o.xy_distance_mm = config.support_xy_distance_mm;
  const check::GridFrame frame = check::frame_for(p.moves, Vec2::Zero(), Vec2::Zero(), o.cell_mm);
  p.beads = check::check_bead_support(p.moves, frame, o);
  return p;
}

std::string first_faults(const std::vector<check::BeadFault>& faults) {
  std::string text;
  for (std::size_t i = 0; i < faults.size() && i < 3; ++i) text += "\n  " + faults[i].describe();
  return text;
}

std::string notes_of(const SliceResult& r) {
  std::string text;
  for (const std::string& note : r.notes) text += note + "\n";
  return text;
}

// Every wall rests on material or support, support keeps its gaps, the cone meets nothing.
// 'needs_support': the part overhangs more than the threshold, so support must be printed.
void expect_fully_supported(const Printed& p, const PrintConfig& config, bool needs_support = true) {
  EXPECT_GT(p.beads.wall_samples, 100u);
  if (needs_support) EXPECT_GT(p.beads.support_samples, 0u) << "no support printed";
  EXPECT_TRUE(p.beads.unsupported_walls.empty())
      << p.beads.unsupported_walls.size() << " wall moves over air, first:" << first_faults(p.beads.unsupported_walls);
  EXPECT_TRUE(p.beads.z_gap_faults.empty())
      << p.beads.z_gap_faults.size() << " support moves within the z gap, first:" << first_faults(p.beads.z_gap_faults);
  EXPECT_TRUE(p.beads.xy_gap_faults.empty())
      << p.beads.xy_gap_faults.size() << " moves within the xy gap, first:" << first_faults(p.beads.xy_gap_faults);
  const check::CheckOptions options = check::options_from(config);
  const check::Replay replay =
      check::replay_moves(p.moves, options, check::frame_for(p.moves, Vec2::Zero(), Vec2::Zero(), 0.2));
  EXPECT_TRUE(replay.collisions.empty()) << replay.collisions.size() << " collisions, first: "
                                         << (replay.collisions.empty() ? "" : replay.collisions.front().describe());
}

const TriangleMesh& t_part() {
  static const TriangleMesh mesh = models::make_t_part(4.0, 4.0, 12.0, 1.6);
  return mesh;
}
const TriangleMesh& sphere() {
  static const TriangleMesh mesh = models::make_sphere(6.0, 24);
  return mesh;
}

TEST(SupportEverywhere, HoldsEveryWallOfTheT) {
  const PrintConfig c = config_with("everywhere");
  expect_fully_supported(print(t_part(), c), c);
}

TEST(SupportEverywhere, HoldsEveryWallOfTheSphere) {
  const PrintConfig c = config_with("everywhere");
  expect_fully_supported(print(sphere(), c), c);
}

TEST(SupportEverywhere, HoldsASeventyDegreeWall) {
  const PrintConfig c = config_with("everywhere");
  expect_fully_supported(print(models::make_leaning_block(6.0, 6.0, 5.0, 70.0), c), c);
}

TEST(SupportEverywhere, LeavesAFortyFiveDegreeWallToHoldItself) {
  const PrintConfig c = config_with("everywhere");
  const Printed p = print(models::make_leaning_block(6.0, 6.0, 5.0, 45.0), c);
  expect_fully_supported(p, c, false);
  EXPECT_EQ(p.beads.support_samples, 0u) << "a 45 degree wall is within the 50 degree threshold";
}

TEST(SupportEverywhere, HoldsEveryWallOfADeckBridgingTwoPillars) {
  // The deck's walls along the gap lie on the bridge infill of the layer below, not on support.
  const PrintConfig c = config_with("everywhere");
  const Printed p = print(models::make_bridge_on_pillars(3.0, 6.0, 4.0, 8.0, 1.2), c);
  expect_fully_supported(p, c, false);
}

// A family of parts: walls leaning 55 to 80 degrees and Ts of several column, cap and height
// sizes. Each, with support everywhere, has every wall held, keeps the gaps and meets no cone;
// with support off the same replay finds walls on air on the Ts and on walls stepping out more
// than a bead per 0.2 mm layer (beyond about 67 degrees; 55 to 65 degree walls still overlap the bead
// below, though the 50 degree threshold supports them).
struct OverhangCase {
  std::string name;
  TriangleMesh mesh;
  bool on_air_without_support;
};

std::vector<OverhangCase> overhang_family() {
  std::vector<OverhangCase> cases;
  for (const double lean : {55.0, 60.0, 65.0, 75.0, 80.0})
    cases.push_back({"leaning_" + std::to_string(static_cast<int>(lean)), models::make_leaning_block(5.0, 5.0, 3.0, lean),
                     lean > 70.0});
  const double sizes[][4] = {{3.0, 2.0, 9.0, 1.2}, {5.0, 3.5, 10.0, 1.0}, {2.5, 5.0, 7.0, 2.0}, {6.0, 1.0, 14.0, 1.4}};
  for (const auto& t : sizes)
    cases.push_back({"t_" + std::to_string(static_cast<int>(t[0] * 10)) + "_" + std::to_string(static_cast<int>(t[2])),
                     models::make_t_part(t[0], t[1], t[2], t[3]), true});
  return cases;
}

class SupportFamily : public ::testing::TestWithParam<std::size_t> {};

TEST_P(SupportFamily, EverywhereHoldsEveryWallAndOffLeavesSomeOnAir) {
  static const std::vector<OverhangCase> cases = overhang_family();
  const OverhangCase& part = cases[GetParam()];
  SCOPED_TRACE(part.name);
  const PrintConfig on = config_with("everywhere");
  expect_fully_supported(print(part.mesh, on), on);
  const Printed off = print(part.mesh, config_with("off"));
  EXPECT_EQ(off.beads.unsupported_walls.empty(), !part.on_air_without_support)
      << off.beads.unsupported_walls.size() << " walls on air without support" << first_faults(off.beads.unsupported_walls);
}

INSTANTIATE_TEST_SUITE_P(LeaningWallsAndTs, SupportFamily, ::testing::Range<std::size_t>(0, 9));

TEST(SupportEverywhere, TheGapChecksCatchSupportLaidAgainstThePart) {
  // Support printed with no gaps, judged against the default gaps: the checks must say so.
  PrintConfig touching = config_with("everywhere");
  touching.support_z_distance_mm = 0.0;
  touching.support_xy_distance_mm = 0.0;
  Printed p = print(t_part(), touching);
  check::BeadSupportOptions o;
  o.z_distance_mm = PrintConfig().support_z_distance_mm;
  o.xy_distance_mm = PrintConfig().support_xy_distance_mm;
  const check::BeadSupportReport judged =
      check::check_bead_support(p.moves, check::frame_for(p.moves, Vec2::Zero(), Vec2::Zero(), o.cell_mm), o);
  EXPECT_FALSE(judged.z_gap_faults.empty()) << "the cap lies straight on its support";
  EXPECT_FALSE(judged.xy_gap_faults.empty()) << "the support stands against the column";
}

TEST(SupportOff, TheReplayFindsTheTAndTheSeventyDegreeWallOnAir) {
  const PrintConfig c = config_with("off");
  const Printed t = print(t_part(), c);
  EXPECT_FALSE(t.beads.unsupported_walls.empty()) << "the T's cap is laid on air without support";
  const Printed at70 = print(models::make_leaning_block(6.0, 6.0, 5.0, 70.0), c);
  EXPECT_FALSE(at70.beads.unsupported_walls.empty()) << "a 70 degree wall steps out more than a bead per layer";
  // The same check passes a wall that holds itself: it is not failing everything.
  const Printed at45 = print(models::make_leaning_block(6.0, 6.0, 5.0, 45.0), c);
  EXPECT_TRUE(at45.beads.unsupported_walls.empty()) << first_faults(at45.beads.unsupported_walls);
}

TEST(SupportOff, TheNotesNameTheUnsupportedAreaAndWhereItStarts) {
  const PrintConfig c = config_with("off");
  const Printed t = print(t_part(), c);
  EXPECT_NEAR(t.result.overhangs.unsupported_area_mm2, 128.0, 3.0);
  const std::string notes = notes_of(t.result);
  EXPECT_NE(notes.find("support: 12"), std::string::npos) << notes;  // 128 mm2, one decimal
  EXPECT_NE(notes.find("starting at layer 2"), std::string::npos) << notes;  // the cap's first layer (1-based)
  EXPECT_NE(notes.find("set support: everywhere"), std::string::npos) << notes;
  const Printed s = print(sphere(), c);
  EXPECT_GT(s.result.overhangs.unsupported_area_mm2, 20.0);
  EXPECT_NE(notes_of(s.result).find("starting at layer 2 "), std::string::npos) << notes_of(s.result);
  EXPECT_EQ(s.gcode.find(";TYPE:Support material"), std::string::npos) << "support is off";
}

TEST(Bridges, ADeckOnTwoPillarsPrintsBridgeInfillAcrossAtBridgeSpeed) {
  PrintConfig c = config_with("everywhere");
  c.bridge_speed_mm_s = 17.0;
  c.bridge_flow_ratio = 0.8;
  const Printed p = print(models::make_bridge_on_pillars(3.0, 6.0, 4.0, 8.0, 1.2), c);
  EXPECT_EQ(p.gcode.find(";TYPE:Support material"), std::string::npos) << "a bridge is not supported";
  int role = -1;
  for (std::size_t k = 0; k < p.moves.roles.size(); ++k)
    if (p.moves.roles[k] == "Bridge infill") role = static_cast<int>(k);
  ASSERT_GE(role, 0) << "no ;TYPE:Bridge infill";
  double along_x = 0.0, across = 0.0;
  for (const check::Move& m : p.moves.moves) {
    if (!m.extrusion || m.role != role) continue;
    const Vec3 d = m.to - m.from;
    (std::abs(d.x()) > std::abs(d.y()) ? along_x : across) += d.head<2>().norm();
  }
  EXPECT_GT(along_x, 4.0 * across) << "bridge lines run pillar to pillar";
  EXPECT_NE(p.gcode.find("F1020"), std::string::npos) << "17 mm/s bridge speed";
}

}  // namespace
}  // namespace nps
