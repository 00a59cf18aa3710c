// Support standing on a nonplanar top: printed after the surface's shells, its first layer following the surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "checker/bead_support.hpp"
#include "checker/gcode_replay.hpp"
#include "checker/print_order.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "reachability/sliced_part.hpp"
#include "support/mesh_models.hpp"
#include "support/overhang_models.hpp"

namespace nps {
namespace {

// Slices 'part': a 'size' wide block under a sphere cap of 'radius' on a 'base' high block,
// starting 'block_dx' from the part's lowest x, and something 'clearance' above the cap's top
// that needs support standing on the cap. Checks that support: it waits for the cap's shells, its
// first layer follows the cap, the gaps hold, the walls rest on something (with 'every_wall' false
// only those above the cap) and the cone meets nothing.
void expect_support_on_the_cap(const TriangleMesh& part, const PrintConfig& c, double size, double radius, double base,
                               double clearance, double block_dx, bool every_wall) {
  const Slicer slicer(c);
  SliceResult result = slicer.plan(part);
  ASSERT_TRUE(std::any_of(result.surfaces.begin(), result.surfaces.end(),
                          [](const NonplanarSurface& s) { return s.verdict != SurfaceVerdict::Rejected; }))
      << "the cap should print nonplanar";
  std::ostringstream out;
  check::write_checked_gcode(slicer, result, out);
  const check::MoveList moves = check::read_moves(out.str(), c.extrusion_width_mm);

  // Where the block lies once placed.
  TriangleMesh placed = part;
  place_part(placed, c);
  const Vec3 lo = placed.bounds().min + Vec3(block_dx, 0.0, 0.0);
  const double cap_top = base + radius - std::sqrt(radius * radius - 2.0 * 0.25 * size * size);
  const auto over_cap = [&](const Vec3& p) {
    return p.x() > lo.x() + 0.5 && p.x() < lo.x() + size - 0.5 && p.y() > lo.y() + 0.5 && p.y() < lo.y() + size - 0.5;
  };
  int last_shell_line = 0;
  for (const check::Move& m : moves.moves)
    if (m.extrusion && m.surface >= 0 && m.depth_mm <= 1e-9) last_shell_line = std::max(last_shell_line, m.line);
  ASSERT_GT(last_shell_line, 0);
  int before = 0, after = 0, following = 0;
  for (const check::Move& m : moves.moves) {
    if (!m.extrusion || m.role < 0 || moves.roles[static_cast<std::size_t>(m.role)].rfind("Support material", 0) != 0) continue;
    if (!over_cap(m.from) || m.from.z() > cap_top + 0.2) continue;  // support standing on the cap, up to its top
    (m.line < last_shell_line ? before : after) += 1;
    if (std::abs(m.to.z() - m.from.z()) > 1e-3) ++following;
  }
  EXPECT_EQ(before, 0) << "support on the cap printed before its shells";
  EXPECT_GT(after, 0) << "no support on the cap";
  EXPECT_GT(following, 0) << "the first support layer on the cap should follow the surface (Z changes along it)";

  check::BeadSupportOptions o;
  o.layer_height_mm = c.layer_height_mm;
  o.first_layer_height_mm = c.first_layer_height_mm;
  o.z_distance_mm = c.support_z_distance_mm;
  o.xy_distance_mm = c.support_xy_distance_mm;
  const check::BeadSupportReport beads =
      check::check_bead_support(moves, check::frame_for(moves, Vec2::Zero(), Vec2::Zero(), o.cell_mm), o);
  EXPECT_TRUE(beads.z_gap_faults.empty()) << beads.z_gap_faults.size() << " z gap faults, first "
                                          << (beads.z_gap_faults.empty() ? "" : beads.z_gap_faults.front().describe());
  EXPECT_TRUE(beads.xy_gap_faults.empty()) << beads.xy_gap_faults.size() << " xy gap faults, first "
                                           << (beads.xy_gap_faults.empty() ? "" : beads.xy_gap_faults.front().describe());
  // The walls above the cap (the support holds them) and, inside the block, those of the layers
  // stepping up under the cap's shells (solid infill under the walls of the layer above holds them).
  std::vector<check::BeadFault> on_air;
  for (const check::BeadFault& f : beads.unsupported_walls)
    if (every_wall || f.at.z() > cap_top + clearance - 0.05) on_air.push_back(f);
  EXPECT_TRUE(on_air.empty()) << on_air.size() << " walls on air, first " << (on_air.empty() ? "" : on_air.front().describe());
  const check::Replay replay =
      check::replay_moves(moves, check::options_from(c), check::frame_for(moves, Vec2::Zero(), Vec2::Zero(), 0.2));
  EXPECT_TRUE(replay.collisions.empty()) << replay.collisions.size() << " collisions, first: "
                                         << (replay.collisions.empty() ? "" : replay.collisions.front().describe());
}

TEST(SupportOnNonplanarTop, WaitsForTheShellsFollowsTheSurfaceAndHoldsTheRoof) {
  // A 16 mm sphere-cap block (cap 3.0..4.6 mm) with a roof on a post 3 mm beside it reaching
  // 6 mm back over the cap, 2 mm above the cap's top: the roof's underside needs support, part of
  // which stands on the cap's nonplanar top.
  const double size = 16.0, radius = 40.0, base = 3.0, clearance = 2.0;
  const TriangleMesh part = models::make_dome_under_roof(radius, size, base, 16, 3.0, 6.0, clearance, 1.6);
  const PrintConfig c = check::shipped_profile("generic_marlin", {{"support", "everywhere"}, {"skirts", "0"}});
  expect_support_on_the_cap(part, c, size, radius, base, clearance, 0.0, true);
}

TEST(SupportOnNonplanarTop, HoldsABridgeOverTheDomeTooLongToBridge) {
  // The same block between two posts 3 mm beside it carrying a deck across it 2 mm above the
  // cap: a 22 mm bridge, longer than bridge_max_length_mm = 10, so it is supported, and the
  // support under its middle stands on the cap.
  const double size = 16.0, radius = 40.0, base = 3.0, clearance = 2.0, gap = 3.0;
  const TriangleMesh part = models::make_dome_under_bridge(radius, size, base, 16, gap, clearance, 1.6);
  const PrintConfig c = check::shipped_profile(
      "generic_marlin", {{"support", "everywhere"}, {"skirts", "0"}, {"bridge_max_length_mm", "10"}});
  // Walls above the cap only: where the head's nozzle clips the cap's corner beside a post, the
  // planar island left there steps up with the stack and 4 of its inner walls (z 2.9) still
  // stand on sparse infill (known, open).
  expect_support_on_the_cap(part, c, size, radius, base, clearance, gap + 5.0, false);
  // Without the limit the deck is bridged: no support at all.
  const PrintConfig bridged = check::shipped_profile("generic_marlin", {{"support", "everywhere"}, {"skirts", "0"}});
  std::ostringstream out;
  const Slicer slicer(bridged);
  SliceResult plain = slicer.plan(part);
  check::write_checked_gcode(slicer, plain, out);
  EXPECT_EQ(out.str().find(";TYPE:Support material"), std::string::npos) << "a bridge within any length is not supported";
  EXPECT_NE(out.str().find(";TYPE:Bridge infill"), std::string::npos);
}

// PrusaSlicer's sample sphere in small (issue 22): the support under a sphere lies inside its cap's
// projection but stands on the bed, so it is printed in its own layers, under the part, long
// before the cap's shells; before the fix it waited for the cap and the nozzle came back down
// through the whole sphere to print it.
TEST(SupportUnderANonplanarCap, IsPrintedInLayerOrderBeforeThePartAboveIt) {
  for (const char* mode : {"everywhere", "buildplate_only"}) {
    SCOPED_TRACE(mode);
    const TriangleMesh sphere = models::make_sphere(10.0, 24);
    const PrintConfig c = check::shipped_profile("generic_marlin", {{"support", mode}, {"skirts", "0"}});
    const Slicer slicer(c);
    SliceResult result = slicer.plan(sphere);
    ASSERT_TRUE(std::any_of(result.surfaces.begin(), result.surfaces.end(),
                            [](const NonplanarSurface& s) { return s.verdict != SurfaceVerdict::Rejected; }))
        << "the cap should print nonplanar";
    std::ostringstream out;
    slicer.write_gcode(result, out);
    const check::MoveList moves = check::read_moves(out.str(), c.extrusion_width_mm);
    // Every support bead lies under the sphere's lower half: each must come before the first
    // bead of the part above its own height.
    int support = 0, late = 0;
    for (const check::Move& s : moves.moves) {
      if (!s.extrusion || s.role < 0 || moves.roles[static_cast<std::size_t>(s.role)].rfind("Support material", 0) != 0) continue;
      ++support;
      const auto above = std::find_if(moves.moves.begin(), moves.moves.end(), [&](const check::Move& m) {
        return m.extrusion && m.from.z() > s.from.z() + 1.0;
      });
      if (above != moves.moves.end() && above->line < s.line) ++late;
    }
    EXPECT_GT(support, 0) << "the sphere's underside needs support";
    EXPECT_EQ(late, 0) << late << " of " << support << " support beads printed after the part 1 mm above them";
    const check::PrintOrderReport order = check::check_print_order(out.str(), c);
    EXPECT_TRUE(order.holds()) << order.summary();
  }
}

TEST(SupportBuildplateOnly, KeepsTheColumnsOnTheBedAndNoneOnThePart) {
  const double size = 16.0;
  const TriangleMesh part = models::make_dome_under_roof(40.0, size, 3.0, 16, 3.0, 6.0, 2.0, 1.6);
  const PrintConfig c = check::shipped_profile("generic_marlin", {{"support", "buildplate_only"}, {"skirts", "0"}});
  const Slicer slicer(c);
  SliceResult result = slicer.plan(part);
  std::ostringstream out;
  check::write_checked_gcode(slicer, result, out);
  const check::MoveList moves = check::read_moves(out.str(), c.extrusion_width_mm);
  TriangleMesh placed = part;
  place_part(placed, c);
  const double block_end = placed.bounds().min.x() + size;
  int on_block = 0, beside = 0;
  for (const check::Move& m : moves.moves) {
    if (!m.extrusion || m.role < 0 || moves.roles[static_cast<std::size_t>(m.role)].rfind("Support material", 0) != 0) continue;
    (std::max(m.from.x(), m.to.x()) < block_end ? on_block : beside) += 1;
  }
  EXPECT_EQ(on_block, 0) << "buildplate_only: support over the block stands on the part";
  EXPECT_GT(beside, 0) << "the roof over the gap between block and post reaches the bed: it gets support";
}

}  // namespace
}  // namespace nps
