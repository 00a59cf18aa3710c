// Tests of the checker's URDF head: its underside against numbers read off the URDF files by hand, and replays it must fail or pass.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "checker/gcode_moves.hpp"
#include "checker/gcode_replay.hpp"
#include "checker/head_underside.hpp"
#include "checker/urdf_head.hpp"
#include "reachability/sliced_part.hpp"

namespace nps::check {
namespace {

const std::string kPackage = checker_package_dir();

HeadUnderside underside_of(const std::string& urdf) {
  return HeadUnderside::from_model(read_urdf_head(kPackage + "/" + urdf, kPackage));
}

// Expects the underside over 'offset' (tip at 'tip') to be 'z' (up to 'below' lower: a cell
// holds the lowest point over any part of it) and to belong to 'link'.
void expect_underside(const HeadUnderside& u, Vec2 offset, Vec2 tip, double z, const std::string& link,
                      double below = 1e-3) {
  const UndersidePoint p = u.at(offset, tip);
  EXPECT_LE(p.z_mm, z + 1e-3) << "at (" << offset.x() << ", " << offset.y() << "): " << p.part;
  EXPECT_GE(p.z_mm, z - below) << "at (" << offset.x() << ", " << offset.y() << "): " << p.part;
  EXPECT_EQ(p.part, link) << "at (" << offset.x() << ", " << offset.y() << ")";
}

void expect_nothing(const HeadUnderside& u, Vec2 offset, Vec2 tip) {
  const UndersidePoint p = u.at(offset, tip);
  EXPECT_TRUE(std::isinf(p.z_mm)) << "at (" << offset.x() << ", " << offset.y() << ") with the tip at (" << tip.x()
                                  << ", " << tip.y() << "): " << p.part << " at " << p.z_mm;
}

TEST(CheckerHead, E3dSlimUndersideMatchesTheUrdfText) {
  // e3d_slim.urdf: every head frame sits at the tip (its fixed joints have no origin), so the
  // collision origins and sizes are the offsets (metres -> mm):
  //   heater_block box at (2, 0, 8.75), 20 x 16 x 11.5: x -8..12, y -8..8, from z 3.0
  //   heat_sink cylinder r 11.15 at z 30, length 26: from z 17.0 (its heat break r 3.5 from 14.5)
  //   fan_duct ring mesh (r 15..22, z 0..6) at z 10: from z 10.0
  //   x_carriage box at (0, 28, 43.5), 44 x 28 x 63: x -22..22, y 14..42, from z 12.0
  //   x_gantry rods r 4 along x at y 28, z 20 and 65; 340 mm long about x = 125 on the bed
  //   nozzle mesh: a frustum r 0.25 at z 0 to r 3.5 at z 3, so z = (r - 0.25) * 3 / 3.25
  const HeadUnderside u = underside_of("urdf/e3d_slim.urdf");
  const Vec2 tip(100, 100);
  expect_underside(u, Vec2(5, 0), tip, 3.0, "heater_block");
  expect_underside(u, Vec2(-9.5, 0), tip, 17.0, "heat_sink");
  expect_underside(u, Vec2(0, -18), tip, 10.0, "fan_duct");
  expect_underside(u, Vec2(0, 30), tip, 12.0, "x_carriage");
  expect_underside(u, Vec2(0, 0), tip, 0.0, "nozzle");
  // The flank is 42.7 degrees: a 0.05 mm cell may start up to 0.05 * sqrt(2) * 3 / 3.25 lower.
  expect_underside(u, Vec2(2, 0), tip, (2.0 - 0.25) * 3.0 / 3.25, "nozzle", 0.07);
  expect_nothing(u, Vec2(12.5, 0), tip);  // past the heater block, inside the fan duct ring
  // The rods ride with the head in y and z but not along x: bed x -45..295 wherever the tip is.
  expect_underside(u, Vec2(30, 28), tip, 16.0, "x_gantry", 0.01);
  expect_underside(u, Vec2(-140, 28), tip, 16.0, "x_gantry", 0.01);  // bed x -40
  expect_nothing(u, Vec2(-60, 28), Vec2(10, 100));                    // bed x -50
  expect_nothing(u, Vec2(197, 28), tip);                              // bed x 297
  EXPECT_NEAR(u.lowest(), 0.0, 1e-3);
}

TEST(CheckerHead, Ultimaker2CrossedRodsFollowTheHeadInOneAxisEach) {
  // ultimaker2.urdf: head box 40 x 40 from z 7.5 (centre 30, 45 high); fan_shroud box at
  // (15.5, 0, 12), 19 x 30 x 16: x 6..25, from z 4.0; heater_block 12 x 12 from z 3.5. The rods
  // (r 3) are 35 mm above the tip: y_carriage's along x at dy 0, x_carriage's along y at dx 0,
  // each 300 mm long about 111.5 on the bed (-38.5..261.5).
  const HeadUnderside u = underside_of("urdf/ultimaker2.urdf");
  const Vec2 tip(100, 100);
  expect_underside(u, Vec2(10, 0), tip, 4.0, "fan_shroud");
  expect_underside(u, Vec2(-10, 0), tip, 7.5, "head");
  expect_underside(u, Vec2(-5, 0), tip, 3.5, "heater_block");
  expect_underside(u, Vec2(60, 0), tip, 32.0, "y_carriage", 0.01);
  expect_underside(u, Vec2(0, 60), tip, 32.0, "x_carriage", 0.01);
  expect_nothing(u, Vec2(60, 0), Vec2(210, 100));  // bed x 270: past the rod's end
  expect_nothing(u, Vec2(60, 60), tip);
}

// A wall along x from x 0 to 20 at y = 'y', 'layers' of 0.2 mm, then 'tail'.
std::string wall_then(double y, int layers, const std::string& tail) {
  std::ostringstream g;
  g << "G90\nM82\nG92 E0\n;TYPE:External perimeter\n;WIDTH:0.45\n";
  for (int k = 1; k <= layers; ++k) {
    const double z = 0.2 * k;
    g << ";LAYER_CHANGE\n;Z:" << z << "\nG1 Z" << z << " F600\nG1 X" << (k % 2 ? 0 : 20) << " Y" << y
      << " F9000\nG1 X" << (k % 2 ? 20 : 0) << " E" << k << " F1200\n";
  }
  return g.str() + tail;
}

int line_of(const std::string& gcode, const std::string& start) {
  std::istringstream in(gcode);
  std::string text;
  int found = 0;
  for (int n = 1; std::getline(in, text); ++n)
    if (text.rfind(start, 0) == 0) found = n;
  return found;
}

Replay replay_with(const std::string& gcode, const CheckOptions& o) {
  const MoveList moves = read_moves(gcode, 0.45);
  return replay_moves(moves, o, frame_for(moves, Vec2(-10, -10), Vec2(100, 100), 0.1));
}

CheckOptions default_printer(const std::string& model = "both") {
  return options_from(shipped_profile("generic_marlin", {{"collision_model", model}}));
}

TEST(CheckerHead, TravelBesideATallWallUnderTheFanDuctFails) {
  // A 15 mm wall at y 0, then the head comes down to z 2 at y 18: the cone (40 degrees, 3 mm
  // high) ends 3.6 mm out, the heater block and the heat sink do not reach 18 mm, the carriage is
  // on the +y side; the fan duct ring (15..22 mm out, from 10 mm up) is 15 - 2 - 10 = 3 mm into it.
  const std::string g = wall_then(0.0, 75, "G1 Z20 F600\nG0 X10 Y18 F9000\nG0 Z2 F600\nG0 X15 F9000\n");
  const Replay r = replay_with(g, default_printer());
  ASSERT_FALSE(r.collisions.empty()) << "the fan duct over the wall must be found";
  const Collision& c = r.collisions.front();
  EXPECT_EQ(c.line, line_of(g, "G0 Z2")) << c.describe();
  EXPECT_TRUE(c.travel);
  EXPECT_EQ(c.part, "fan_duct") << c.describe();
  EXPECT_NEAR(c.penetration_mm, 3.0, 0.01) << c.describe();
  EXPECT_NEAR(c.tip.z(), 2.0, 1e-6) << c.describe();
  EXPECT_EQ(c.contact_line, line_of(g, "G1 X20 E75")) << c.describe();
  EXPECT_EQ(r.collisions.size(), 2u) << "the descent and the travel along the wall";
  // The cone alone sees nothing: this is what the URDF adds.
  EXPECT_TRUE(replay_with(g, default_printer("cone")).collisions.empty());
}

TEST(CheckerHead, ExtrusionBackDownThroughAColumnFails) {
  // A 5 mm column (25 layers of a 2 mm line at y 50), then the head goes down 30 mm beside it
  // (clear) and extrudes a line at z 0.5 through it: the print-order violation of support
  // printed under a finished part. The nozzle mesh at the tip is 5 - 0.5 = 4.5 mm into it.
  std::ostringstream g;
  g << "G90\nM82\nG92 E0\n;TYPE:Perimeter\n;WIDTH:0.45\n";
  for (int k = 1; k <= 25; ++k)
    g << ";LAYER_CHANGE\nG1 Z" << 0.2 * k << " F600\nG1 X49 Y50 F9000\nG1 X51 E" << k << " F1200\n";
  g << "G1 Z8 F600\nG0 X50 Y80 F9000\nG0 Z0.5 F600\n;TYPE:Support material\nG1 Y20 E40 F1200\n";
  const std::string gcode = g.str();
  const Replay both = replay_with(gcode, default_printer());
  ASSERT_EQ(both.collisions.size(), 1u) << (both.collisions.empty() ? "none" : both.collisions.front().describe());
  const Collision& c = both.collisions.front();
  EXPECT_EQ(c.line, line_of(gcode, "G1 Y20"));
  EXPECT_FALSE(c.travel);
  EXPECT_EQ(c.role, "Support material");
  EXPECT_EQ(c.part, "nozzle") << c.describe();
  EXPECT_NEAR(c.penetration_mm, 4.5, 0.01) << c.describe();
  EXPECT_EQ(c.contact_line, line_of(gcode, "G1 X51 E25")) << c.describe();
  // The cone catches it too, capped at its 3 mm height.
  const Replay cone = replay_with(gcode, default_printer("cone"));
  ASSERT_EQ(cone.collisions.size(), 1u);
  EXPECT_EQ(cone.collisions.front().part, "cone");
  EXPECT_NEAR(cone.collisions.front().penetration_mm, 3.0, 0.01);
}

TEST(CheckerHead, TravelAboveTheWallAndFarBesideItPasses) {
  // Over the 15 mm wall and back with the tip 1 mm above its top, then down to z 2 at 30 mm from
  // it, the wall on the side without carriage (the fan duct ends at 22 mm): nothing of the head
  // comes over material.
  const std::string g =
      wall_then(0.0, 75, "G1 Z16 F600\nG0 X10 Y-18 F9000\nG0 Y30\nG0 Z2 F600\nG0 X15 F9000\n");
  const Replay r = replay_with(g, default_printer());
  EXPECT_TRUE(r.collisions.empty()) << r.collisions.front().describe();
  EXPECT_GT(r.samples, 100u);
}

}  // namespace
}  // namespace nps::check
