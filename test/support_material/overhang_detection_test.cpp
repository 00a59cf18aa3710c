// Overhang detection and bridges on parts the test builds: the T, the sphere, leaning walls, a bridge.
#include <gtest/gtest.h>

#include <cmath>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "nonplanar_slicer/slicing/overhangs.hpp"
#include "nonplanar_slicer/slicing/slice_mesh.hpp"
#include "support/overhang_models.hpp"

namespace nps {
namespace {

struct Sliced {
  std::vector<Layer> layers;
  std::vector<ExPolygons> slices;
};

Sliced slice_placed(TriangleMesh mesh, const PrintConfig& config) {
  place_part(mesh, config);
  Sliced s;
  s.layers = plan_layers(mesh.bounds().max.z(), config.first_layer_height_mm, config.layer_height_mm);
  std::vector<double> planes;
  for (const Layer& layer : s.layers) planes.push_back(layer.slice_z_mm);
  s.slices = slice_mesh(mesh, planes);
  return s;
}

OverhangSummary summary_of(const TriangleMesh& mesh, std::vector<LayerOverhangs>* out = nullptr) {
  const PrintConfig config;
  const Sliced s = slice_placed(mesh, config);
  OverhangOptions options;  // 50 degrees from vertical
  std::vector<LayerOverhangs> overhangs = find_overhangs(s.slices, s.layers, options);
  const OverhangSummary summary = summarize_overhangs(overhangs);
  if (out) *out = std::move(overhangs);
  return summary;
}

TEST(OverhangDetection, TheCapOfATOverhangsItsWholeUndersideFromItsFirstLayer) {
  // A 4 mm column 4 mm tall under a 12 mm cap: 144 - 16 mm^2 of underside over air.
  const OverhangSummary s = summary_of(models::make_t_part(4.0, 4.0, 12.0, 1.6));
  EXPECT_NEAR(s.unsupported_area_mm2, 128.0, 3.0);
  ASSERT_EQ(s.start_layers.size(), 1u);
  // Layers: 0.3 then 0.2: the cap at z 4.0 starts in the layer from 4.1 to 4.3 (index 19)...
  // its first layer is the first whose slice plane lies above z = 4.
  PrintConfig config;
  const Sliced sliced = slice_placed(models::make_t_part(4.0, 4.0, 12.0, 1.6), config);
  const Layer& start = sliced.layers[static_cast<std::size_t>(s.start_layers[0])];
  EXPECT_GT(start.slice_z_mm, 4.0);
  EXPECT_LT(start.slice_z_mm - 4.0, start.height_mm());
  EXPECT_EQ(s.bridges, 0) << "a cap on one column rests on nothing at a second place";
}

TEST(OverhangDetection, ASphereOverhangsBelowItsFortyDegreeLatitudeOnly) {
  // Slopes more than 50 degrees from vertical: the cap within 40 degrees of the lower pole,
  // seen from below a disc of radius R sin 40. Flatter than 50 degrees nothing counts.
  const double radius = 8.0;
  const OverhangSummary s = summary_of(models::make_sphere(radius, 32));
  const double cap = M_PI * std::pow(radius * std::sin(40.0 * M_PI / 180.0), 2);
  EXPECT_GT(s.unsupported_area_mm2, 0.8 * cap);
  EXPECT_LT(s.unsupported_area_mm2, 1.1 * cap);
  ASSERT_FALSE(s.start_layers.empty());
  EXPECT_LE(s.start_layers.front(), 2) << "the sphere overhangs from its lowest layers";
}

TEST(OverhangDetection, FortyFiveDegreeWallsHoldThemselvesSeventyDegreeOnesDoNot) {
  const OverhangSummary at45 = summary_of(models::make_leaning_block(6.0, 6.0, 5.0, 45.0));
  EXPECT_LT(at45.unsupported_area_mm2, 0.5) << "45 degrees is within the 50 degree threshold";
  const OverhangSummary at70 = summary_of(models::make_leaning_block(6.0, 6.0, 5.0, 70.0));
  // Seen from below the leaning side is 5 tan 70 x 6 mm.
  const double underside = 5.0 * std::tan(70.0 * M_PI / 180.0) * 6.0;
  EXPECT_GT(at70.unsupported_area_mm2, 0.85 * underside);
  EXPECT_LT(at70.unsupported_area_mm2, 1.1 * underside);
}

TEST(OverhangDetection, ADeckOnTwoPillarsIsABridgeAcrossTheGap) {
  std::vector<LayerOverhangs> overhangs;
  const OverhangSummary s = summary_of(models::make_bridge_on_pillars(3.0, 6.0, 4.0, 8.0, 1.2), &overhangs);
  EXPECT_LT(s.unsupported_area_mm2, 0.5) << "a bridge needs no support";
  int found = 0;
  for (const LayerOverhangs& layer : overhangs) {
    for (const Bridge& bridge : layer.bridges) {
      ++found;
      // The pillars stand apart in x: lines along x end on both.
      const double angle = std::fmod(bridge.angle_deg + 180.0, 180.0);
      EXPECT_TRUE(angle < 10.0 || angle > 170.0) << "bridge direction " << bridge.angle_deg << " deg, expected along x";
      EXPECT_NEAR(area_mm2(bridge.area), 8.0 * 6.0, 6.0);
    }
  }
  EXPECT_EQ(found, 1) << "the deck's first layer is the one bridge";
}

}  // namespace
}  // namespace nps
