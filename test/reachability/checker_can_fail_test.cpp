// Tests of the independent checker itself on hand-written G-code and hand-built meshes: it finds what it must find.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "checker/gcode_moves.hpp"
#include "checker/gcode_replay.hpp"
#include "checker/part_judgement.hpp"
#include "support/mesh_models.hpp"

namespace nps::check {
namespace {

// A 45 degree / 7.5 mm cone with the tip zone of a 0.4 mm nozzle.
CheckOptions nozzle_only() {
  CheckOptions o;
  o.cone = Cone{45.0, 7.5, 0.3, 0.8};
  return o;
}

// Prints a straight wall: 'layers' lines 20 mm long along y at x = 'x', 0.2 mm layers.
std::string wall_gcode(double x, int layers) {
  std::ostringstream g;
  g << "G90\nM82\nG92 E0\n;TYPE:External perimeter\n;WIDTH:0.45\n";
  double e = 0.0;
  for (int k = 1; k <= layers; ++k) {
    const double z = 0.2 * k;
    g << ";LAYER_CHANGE\n;Z:" << z << "\nG1 Z" << z << " F600\nG1 X" << x << " Y" << (k % 2 ? 0 : 20) << " F9000\n";
    e += 1.0;
    g << "G1 Y" << (k % 2 ? 20 : 0) << " E" << e << " F1200\n";
  }
  return g.str();
}

TEST(CheckerReplay, MoveThatDipsTheConeIntoAWallIsACollisionAtItsLine) {
  // A 4 mm wall (20 layers of 0.45 mm beads) centred on x = 10, then a nonplanar extrusion at
  // z = 0.6 passing 1 mm beside its centre: the wall's face cell (centre x = 10.2) is 0.8 mm
  // away, where the 45 degree cone is 0.8 mm above the tip; the wall stands 3.4 mm above it, so
  // it is 2.6 mm inside (vertically).
  std::string g = wall_gcode(10.0, 20);
  g += ";TYPE:Top solid infill\n;NONPLANAR:surface 3 depth 0\nG1 X11 Y5 Z0.6 F9000\nG1 X11 Y15 Z0.6 E30 "
       "F1200\n;NONPLANAR:none\n";
  const MoveList moves = read_moves(g, 0.45);
  const Replay r = replay_moves(moves, nozzle_only(), frame_for(moves, Vec2(0, 0), Vec2(20, 20), 0.1));
  ASSERT_FALSE(r.collisions.empty()) << "the cone beside the wall must meet it";
  int dipping_line = 0;
  std::istringstream lines(g);
  std::string text;
  for (int n = 1; std::getline(lines, text); ++n)
    if (text.rfind("G1 X11 Y15", 0) == 0) dipping_line = n;
  bool found = false;
  for (const Collision& c : r.collisions) {
    if (c.line != dipping_line) continue;
    found = true;
    EXPECT_NEAR(c.penetration_mm, 4.0 - 0.6 - 0.8, 0.01) << c.describe();
    EXPECT_EQ(c.move_surface, 3);
    EXPECT_FALSE(c.travel);
  }
  EXPECT_TRUE(found) << "no collision reported at line " << dipping_line
                     << " (first: " << r.collisions.front().describe() << ")";
}

TEST(CheckerReplay, SameMoveFarEnoughFromTheWallIsClear) {
  // 4 mm beside the 4 mm wall the cone (45 degrees) clears it: 3.4 mm < 4 mm. The move travels
  // there high above the wall first.
  std::string g = wall_gcode(10.0, 20);
  g += "G1 Z8 F600\nG1 X14.5 Y5 F9000\nG1 Z0.6 F600\n;NONPLANAR:surface 3 depth 0\nG1 X14.5 Y15 Z0.6 E30 F1200\n";
  const MoveList moves = read_moves(g, 0.45);
  const Replay r = replay_moves(moves, nozzle_only(), frame_for(moves, Vec2(0, 0), Vec2(20, 20), 0.1));
  EXPECT_TRUE(r.collisions.empty()) << r.collisions.front().describe();
}

TEST(CheckerReplay, TallWallBeyondTheConeTopStillHitsWithItsPartBelowTheTop) {
  // A 30 mm wall and a travel coming down 5 mm beside its centre (4.8 mm from its face cell):
  // the cone (45 degrees, 7.5 mm) is 4.8 mm up there; once the tip is 7.5 mm or more below the
  // wall's top, the wall's part below the cone top is inside by 7.5 - 4.8 = 2.7 mm.
  std::string g = wall_gcode(10.0, 150);
  g += "G1 Z40 F600\nG1 X15 Y10 F9000\nG1 Z0.2 F600\n";
  const MoveList moves = read_moves(g, 0.45);
  const Replay r = replay_moves(moves, nozzle_only(), frame_for(moves, Vec2(0, 0), Vec2(20, 20), 0.1));
  ASSERT_FALSE(r.collisions.empty());
  EXPECT_NEAR(r.collisions.back().penetration_mm, 7.5 - 4.8, 0.01) << r.collisions.back().describe();
  EXPECT_TRUE(r.collisions.back().travel);
}

TEST(CheckerReplay, NeighbouringBeadsOfOneLayerAreInsideTheTipZone) {
  // Lines 0.45 mm apart at one height, and a second layer: nothing is above the tip beyond the
  // 0.3 mm tip zone, so no collision.
  std::ostringstream g;
  g << "G90\nM83\n;WIDTH:0.45\n";
  for (int layer = 1; layer <= 2; ++layer)
    for (int k = 0; k < 20; ++k) g << "G1 X" << 0.45 * k << " Y0 Z" << 0.2 * layer << " F9000\nG1 Y10 E0.5\n";
  const MoveList moves = read_moves(g.str(), 0.45);
  const Replay r = replay_moves(moves, nozzle_only(), frame_for(moves, Vec2(0, 0), Vec2(10, 10), 0.1));
  EXPECT_TRUE(r.collisions.empty()) << r.collisions.front().describe();
}

TEST(CheckerReader, BadNonplanarCommentIsAnErrorNamingTheLine) {
  try {
    read_moves("G90\n;NONPLANAR:surfce 1 depth 0\n", 0.45);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

TEST(CheckerReader, RelativeExtrusionRetractsAndResetsTellExtrusionsFromTravels) {
  const MoveList m =
      read_moves("G90\nM83\nG1 X10 E1\nG1 E-2\nG1 X20\nG1 E2\nM82\nG92 E0\nG1 X30 E0.5\nG1 X40 E0.4\n", 0.45);
  // Retract and unretract do not move the head: they are no moves.
  ASSERT_EQ(m.moves.size(), 4u);
  EXPECT_TRUE(m.moves[0].extrusion);
  EXPECT_FALSE(m.moves[1].extrusion);  // travel after the retract
  EXPECT_TRUE(m.moves[2].extrusion);   // absolute after G92 E0
  EXPECT_FALSE(m.moves[3].extrusion);  // E goes back: no material
  EXPECT_DOUBLE_EQ(m.moves[3].from.x(), 30.0);
}

TEST(CheckerJudgement, UncoveredReachableSurfaceShowsAsReachableButNotKept) {
  // A 5 degree tilted box printed as a single planar line: the whole top is reachable (nothing
  // stands near it), none of it is kept nonplanar, and covering a strip with a depth-0 shell
  // counts as kept only there.
  const TriangleMesh box = models::make_tilted_box(20.0, 3.0, 5.0);
  CheckOptions o = nozzle_only();
  std::string g = "G90\nM82\nG92 E0\n;WIDTH:0.45\nG1 Z0.3\nG1 X0 Y0\nG1 X20 E1\n";
  Judgement planar = judge(box, g, o, true);
  ASSERT_EQ(planar.surfaces.size(), 1u);
  EXPECT_NEAR(planar.surfaces[0].reachable_mm2, 400.0, 12.0);
  EXPECT_EQ(planar.kept_on_candidates_mm2, 0.0);
  // Now a depth-0 shell: lines along y, 0.45 mm apart, over x in [0, 5], following the top.
  std::ostringstream shell;
  shell << g << "G1 Z10\n;NONPLANAR:surface 0 depth 0\n";
  double e = 1.0;
  for (double x = 0.225; x < 5.0; x += 0.45) {
    const double z = 3.0 + x * std::tan(5.0 * M_PI / 180.0);
    shell << "G1 X" << x << " Y0.225 Z" << z << "\n";
    shell << "G1 Y19.775 E" << (e += 1.0) << "\n";
  }
  const Judgement kept = judge(box, shell.str(), o, true);
  ASSERT_EQ(kept.surfaces.size(), 1u);
  EXPECT_NEAR(kept.surfaces[0].kept_mm2, 5.0 * 20.0, 8.0);
  EXPECT_LT(kept.path_top.mean_mm, 0.002);
  EXPECT_TRUE(kept.collisions.empty()) << kept.collisions.front().describe();
}

TEST(CheckerReachability, PointsBesideATallPostAreUnreachableAndTheRestReachable) {
  // A 3 degree ramp 30 x 30 mm (2.0 .. 3.57 mm) with a 4 x 4 x 20 mm post at x, y = 13..17. At
  // the home layer (top 3.5 mm) the post stands dz = 3.5 - (2 + x tan 3) above the ramp beside it
  // (0.82 mm at its low face, 0.61 at its high face), and a 45 degree cone meets it from points
  // closer than dz (its face cells' centres 0.05 mm inside the face): bands of 0.77 and 0.56 mm
  // along the low and high faces, 0.665 mm on average along the other two, quarter discs of
  // ~0.7 mm at the corners: 4 * (0.77 + 0.56 + 2 * 0.665) + pi * 0.7^2 = 12.2 mm2.
  const TriangleMesh part = models::make_shells({{models::make_ramp(3.0, 30.0, 30.0, 2.0), Vec3::Zero()},
                                                 {models::make_box(Vec3(4.0, 4.0, 20.0)), Vec3(13.0, 13.0, 0.0)}},
                                                "ramp and post");
  const Judgement j = judge(part, "G90\n;WIDTH:0.45\nG1 X0 Y0 Z0.3\nG1 X30 E1\n", nozzle_only(), true);
  ASSERT_EQ(j.surfaces.size(), 1u);
  const SurfaceResult& s = j.surfaces[0];
  EXPECT_NEAR(s.points_mm2, 900.0 - 16.0, 15.0) << "the post's footprint is no top";
  EXPECT_NEAR(s.points_mm2 - s.reachable_mm2, 12.2, 2.5) << "unreachable area beside the post (0.2 mm grid)";
}

}  // namespace
}  // namespace nps::check
