// Tests of what the slicer reports about nonplanar candidates: measures, verdicts, reasons, notes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "support/mesh_models.hpp"
#include "reachability/sliced_part.hpp"

namespace nps {
namespace {

SliceResult plan(const TriangleMesh& mesh, const PrintConfig& config = PrintConfig()) {
  return Slicer(config).plan(mesh);
}

std::string all_notes(const SliceResult& result) {
  std::string text;
  for (const std::string& note : result.notes) text += "[" + note + "] ";
  return text;
}

bool has_note(const SliceResult& result, const std::string& words) {
  return std::any_of(result.notes.begin(), result.notes.end(),
                     [&](const std::string& note) { return note.find(words) != std::string::npos; });
}

std::size_t nonplanar_path_count(const SliceResult& result) {
  std::size_t count = 0;
  for (const LayerToolpaths& layer : result.toolpaths)
    for (const ExtrusionPath& path : layer.paths) count += path.nonplanar ? 1 : 0;
  return count;
}

// The candidates of 'result' that are not flat tops (flat ones are always there on boxes).
std::vector<NonplanarSurface> sloped(const SliceResult& result) {
  std::vector<NonplanarSurface> out;
  for (const NonplanarSurface& s : result.surfaces)
    if (s.reason.rfind("flat", 0) != 0) out.push_back(s);
  return out;
}

TEST(NonplanarSurfaceReport, FiveDegreeBoxCandidateHasItsAreaSlopeAndHeightRange) {
  const double size = 40.0, low = 5.0, tilt = 5.0;
  const SliceResult result = plan(models::make_tilted_box(size, low, tilt));
  ASSERT_EQ(result.surfaces.size(), 1u) << "expected the tilted top as the only candidate; notes: " << all_notes(result);
  const NonplanarSurface& s = result.surfaces[0];
  const double rise = size * std::tan(tilt * M_PI / 180.0);
  EXPECT_NEAR(s.area_mm2, size * size, 1e-3) << "projected area of the 40 x 40 top";
  EXPECT_NEAR(s.max_slope_deg, tilt, 1e-3);
  EXPECT_NEAR(s.z_min_mm, low, 1e-4) << "the part stands on z = 0, so the low edge stays at " << low;
  EXPECT_NEAR(s.z_max_mm, low + rise, 1e-4);
  EXPECT_NEAR(s.z_max_mm - s.z_min_mm, rise, 1e-4);
  EXPECT_EQ(s.verdict, SurfaceVerdict::Accepted) << "reason: " << s.reason;
  EXPECT_NEAR(s.kept_area_mm2, s.area_mm2, 1e-6);
  EXPECT_EQ(s.collision_layer, -1);
  EXPECT_GT(nonplanar_path_count(result), 0u) << "an accepted surface must be printed nonplanar";
}

TEST(NonplanarSurfaceReport, ScaledAndRotatedFiveDegreeBoxReportsScaledMeasures) {
  PrintConfig config;
  config.scale = 0.5;
  config.rotation_deg = {0.0, 0.0, 30.0};
  const SliceResult result = plan(models::make_tilted_box(40.0, 5.0, 5.0), config);
  ASSERT_EQ(result.surfaces.size(), 1u) << all_notes(result);
  const NonplanarSurface& s = result.surfaces[0];
  EXPECT_NEAR(s.area_mm2, 20.0 * 20.0, 0.05) << "scale 0.5 quarters the area; a turn about Z keeps it (up to the micrometre grid)";
  EXPECT_NEAR(s.max_slope_deg, 5.0, 1e-3) << "uniform scaling and a turn about Z keep the slope";
  EXPECT_NEAR(s.z_max_mm - s.z_min_mm, 20.0 * std::tan(5.0 * M_PI / 180.0), 1e-4);
  EXPECT_NEAR(s.z_min_mm, 2.5, 1e-4);
  EXPECT_EQ(s.verdict, SurfaceVerdict::Accepted) << s.reason;
}

TEST(NonplanarSurfaceReport, NoTopShellMeansNoNonplanarPrintingAndANoteSaysSo) {
  PrintConfig config;
  config.top_solid_layers = 0;
  const SliceResult result = plan(models::make_tilted_box(40.0, 5.0, 5.0), config);
  EXPECT_EQ(nonplanar_path_count(result), 0u);
  EXPECT_TRUE(has_note(result, "top_solid_layers = 0")) << "notes: " << all_notes(result);
}

TEST(NonplanarSurfaceReport, PartWithoutAnyQualifyingFacetSaysWhyInTheNotes) {
  // A 40 degree wedge: its only upward face is steeper than the 20 degree limit.
  const SliceResult result = plan(models::make_ramp(40.0, 20.0, 20.0, 0.0));
  EXPECT_TRUE(result.surfaces.empty()) << "a 40 degree face is no candidate at a 20 degree limit";
  EXPECT_EQ(nonplanar_path_count(result), 0u);
  EXPECT_TRUE(has_note(result, "no upward facet within nonplanar_max_angle_deg = 20.0"))
      << "notes: " << all_notes(result);
}

TEST(NonplanarSurfaceReport, FlatTopIsRejectedAsFlatAndTheNotesSaySo) {
  const SliceResult result = plan(models::make_box(Vec3(20.0, 20.0, 10.0)));
  ASSERT_EQ(result.surfaces.size(), 1u);
  EXPECT_EQ(result.surfaces[0].verdict, SurfaceVerdict::Rejected);
  EXPECT_EQ(result.surfaces[0].reason.rfind("flat", 0), 0u) << "reason: " << result.surfaces[0].reason;
  EXPECT_TRUE(has_note(result, "upward surfaces are flat")) << "notes: " << all_notes(result);
  EXPECT_EQ(nonplanar_path_count(result), 0u);
}

TEST(NonplanarSurfaceReport, SurfaceTallerThanTheLimitIsRejectedAsTooHigh) {
  PrintConfig config;
  config.nonplanar_max_height_mm = 2.0;  // the 5 degree box rises 3.5 mm
  const SliceResult result = plan(models::make_tilted_box(40.0, 5.0, 5.0), config);
  ASSERT_EQ(result.surfaces.size(), 1u);
  EXPECT_EQ(result.surfaces[0].verdict, SurfaceVerdict::Rejected);
  EXPECT_EQ(result.surfaces[0].reason.rfind("too high", 0), 0u) << "reason: " << result.surfaces[0].reason;
  EXPECT_EQ(result.surfaces[0].kept_area_mm2, 0.0);
  EXPECT_EQ(nonplanar_path_count(result), 0u);
}

TEST(NonplanarSurfaceReport, SurfaceSmallerThanTheLimitIsRejectedAsTooSmall) {
  const SliceResult result = plan(models::make_tilted_box(4.0, 5.0, 10.0));  // 16 mm2 < 20
  ASSERT_EQ(result.surfaces.size(), 1u);
  EXPECT_EQ(result.surfaces[0].verdict, SurfaceVerdict::Rejected);
  EXPECT_EQ(result.surfaces[0].reason.rfind("too small", 0), 0u) << "reason: " << result.surfaces[0].reason;
  EXPECT_EQ(nonplanar_path_count(result), 0u);
}

TEST(NonplanarSurfaceReport, SlopeBesideATallPostIsCutByTheCollisionCheckWithItsLayer) {
  const SliceResult result = plan(models::make_slope_beside_post(5.0, 40.0, 5.0, 5.0, 30.0, 2.0));
  const std::vector<NonplanarSurface> slopes = sloped(result);
  ASSERT_EQ(slopes.size(), 1u) << "expected the slope as the one sloped candidate";
  const NonplanarSurface& s = slopes[0];
  EXPECT_NE(s.verdict, SurfaceVerdict::Accepted) << "the head printing the low end would hit the post";
  ASSERT_GE(s.collision_layer, 0);
  const std::string expected = "collision at layer " + std::to_string(s.collision_layer + 1);
  EXPECT_EQ(s.reason.rfind(expected, 0), 0u) << "expected reason starting \"" << expected << "\", got \"" << s.reason << "\"";
  EXPECT_LT(s.kept_area_mm2, s.area_mm2);
  if (s.verdict == SurfaceVerdict::Rejected) EXPECT_EQ(s.kept_area_mm2, 0.0);
  // The collision can only be where the post stands higher than the slope's lowest point.
  EXPECT_GT(result.layers[static_cast<std::size_t>(s.collision_layer)].top_z_mm, s.z_min_mm);
  EXPECT_LE(result.layers[static_cast<std::size_t>(s.collision_layer)].slice_z_mm, s.z_max_mm);
}

TEST(NonplanarSurfaceReport, SlicingTheSamePartTwiceGivesTheSameGcodeBytes) {
  const Slicer slicer{PrintConfig()};
  std::string texts[2];
  for (std::string& text : texts) {
    SliceResult result = slicer.plan(models::make_sphere_cap_block(60.0, 30.0, 4.0, 30));
    std::ostringstream out;
    check::write_checked_gcode(slicer, result, out);
    text = out.str();
  }
  ASSERT_FALSE(texts[0].empty());
  EXPECT_EQ(texts[0].size(), texts[1].size());
  EXPECT_TRUE(texts[0] == texts[1]) << "two runs on the same mesh and settings wrote different G-code";
}

}  // namespace
}  // namespace nps
