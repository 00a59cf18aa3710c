// Tests of the URDF head check: hand-placed walls, slabs and nonplanar paths with known answers.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <set>

#include <octomap/OcTree.h>

#include "nonplanar_slicer/collision/head_collision_check.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "support/mesh_models.hpp"
#include "support/temp_folder.hpp"

namespace nps {
namespace {

const PrinterModel& ultimaker2() {
  static const PrinterModel model =
      PrinterModel::from_urdf_file(NPS_SOURCE_DIR "/urdf/ultimaker2.urdf", NPS_SOURCE_DIR);
  return model;
}

ExtrusionPath line(const std::vector<Vec3>& points, bool nonplanar, int surface_id = -1) {
  ExtrusionPath path;
  path.role = nonplanar ? ExtrusionRole::TopSolidInfill : ExtrusionRole::ExternalPerimeter;
  path.points = points;
  path.width_mm = 0.45;
  path.height_mm = 0.2;
  path.nonplanar = nonplanar;
  path.surface_id = surface_id;
  return path;
}

// 'count' layers of 0.2 mm, each filling the rectangle 'min_xy'..'max_xy' with lines along Y.
std::vector<LayerToolpaths> planar_block(const Vec2& min_xy, const Vec2& max_xy, int count) {
  std::vector<LayerToolpaths> layers;
  for (int i = 0; i < count; ++i) {
    LayerToolpaths layer;
    layer.index = i;
    layer.z_mm = 0.2 * (i + 1);
    layer.height_mm = 0.2;
    for (double x = min_xy.x() + 0.225; x < max_xy.x(); x += 0.45)
      layer.paths.push_back(line({Vec3(x, min_xy.y(), layer.z_mm), Vec3(x, max_xy.y(), layer.z_mm)}, false));
    layers.push_back(std::move(layer));
  }
  return layers;
}

// A nonplanar path along Y at 'x', from y 15 to 35, rising from z 5.0 to 5.2: one layer after
// 'layers', as a shell printed after everything before it.
void add_nonplanar_layer(std::vector<LayerToolpaths>& layers, const std::vector<ExtrusionPath>& paths) {
  LayerToolpaths layer;
  layer.index = static_cast<int>(layers.size());
  layer.z_mm = layers.empty() ? 5.2 : layers.back().z_mm + 0.2;
  layer.height_mm = 0.2;
  layer.paths = paths;
  layers.push_back(std::move(layer));
}

ExtrusionPath path_along_y(double x, int surface_id) {
  std::vector<Vec3> points;
  for (int i = 0; i <= 20; ++i) points.emplace_back(x, 15.0 + i, 5.0 + 0.01 * i);
  return line(points, true, surface_id);
}

// The wall: x 40..41.8, y 10..40, 100 layers up to 20 mm. The fan shroud reaches 6..25 mm out
// on +X, from 4 mm above the tip; the head body +-20 mm, from 7.5 mm.
const Vec2 kWallMin(40.0, 10.0), kWallMax(41.8, 40.0);
constexpr int kWallLayers = 100;

std::set<std::string> links_of(const std::vector<HeadCollision>& collisions) {
  std::set<std::string> links;
  for (const HeadCollision& c : collisions) links.insert(c.link);
  return links;
}

TEST(HeadCollisionCheck, FanShroudHitsTheWallOnItsSide) {
  std::vector<LayerToolpaths> layers = planar_block(kWallMin, kWallMax, kWallLayers);
  const double x = kWallMin.x() - 22.0;  // wall under the shroud, clear of the head body
  add_nonplanar_layer(layers, {path_along_y(x, 7)});

  const auto started = std::chrono::steady_clock::now();
  const std::vector<HeadCollision> collisions = check_head_collisions(layers, ultimaker2(), HeadCheckOptions{});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cout << "[ measured ] head check, 100-layer wall and one nonplanar path: " << seconds * 1000.0 << " ms, "
            << collisions.size() << " collision(s)\n";

  ASSERT_EQ(links_of(collisions), std::set<std::string>{"fan_shroud"}) << "only the shroud reaches the wall";
  const HeadCollision& c = collisions.front();
  EXPECT_EQ(c.layer, kWallLayers) << "the layer of the nonplanar path";
  EXPECT_EQ(c.surface_id, 7);
  EXPECT_TRUE(c.during_travel) << "coming down beside the wall, the shroud meets it before the path starts";
  EXPECT_GE(c.contact_mm.x(), kWallMin.x() - 0.5) << "the contact lies on the wall";
  EXPECT_LE(c.contact_mm.x(), kWallMax.x() + 0.5) << "the contact lies on the wall";
  EXPECT_GT(c.all_tips_mm.size(), 10u) << "the whole path runs beside the wall";
}

TEST(HeadCollisionCheck, WithoutTravelTheCollisionIsOnThePath) {
  std::vector<LayerToolpaths> layers = planar_block(kWallMin, kWallMax, kWallLayers);
  add_nonplanar_layer(layers, {path_along_y(kWallMin.x() - 22.0, 7)});
  HeadCheckOptions options;
  options.check_travel = false;
  const std::vector<HeadCollision> collisions = check_head_collisions(layers, ultimaker2(), options);
  ASSERT_EQ(collisions.size(), 1u) << "one path, one link";
  const HeadCollision& c = collisions.front();
  EXPECT_EQ(c.link, "fan_shroud");
  EXPECT_FALSE(c.during_travel);
  EXPECT_DOUBLE_EQ(c.tip_mm.x(), kWallMin.x() - 22.0) << "the tip is on the path";
  EXPECT_NEAR(c.tip_mm.z(), 5.0, 0.25) << "the tip is on the path";
  EXPECT_GT(c.contact_mm.z(), c.tip_mm.z() + 3.9) << "the shroud's bottom is 4 mm above the tip";
}

TEST(HeadCollisionCheck, ShroudFacingAwayFromTheWallDoesNotHit) {
  std::vector<LayerToolpaths> layers = planar_block(kWallMin, kWallMax, kWallLayers);
  add_nonplanar_layer(layers, {path_along_y(kWallMax.x() + 22.0, 7)});
  const std::vector<HeadCollision> collisions = check_head_collisions(layers, ultimaker2(), HeadCheckOptions{});
  EXPECT_TRUE(collisions.empty()) << "first: " << (collisions.empty() ? "" : collisions.front().link);
}

TEST(HeadCollisionCheck, PathFarFromAnythingDoesNotHit) {
  std::vector<LayerToolpaths> layers = planar_block(kWallMin, kWallMax, kWallLayers);
  add_nonplanar_layer(layers, {path_along_y(150.0, 3)});
  EXPECT_TRUE(check_head_collisions(layers, ultimaker2(), HeadCheckOptions{}).empty());
}

// A 20 x 20 mm slab, 2 mm thick; shells on top: at its own top height (the tip pressing on
// it) and one layer above, wavy, each line beside the one printed before.
TEST(HeadCollisionCheck, NozzleOnItsOwnMaterialIsNoCollision) {
  std::vector<LayerToolpaths> layers = planar_block(Vec2(100, 100), Vec2(120, 120), 10);
  std::vector<ExtrusionPath> shells;
  for (int k = 0; k < 10; ++k) {
    std::vector<Vec3> on_top, above;
    for (double x = 101.0; x <= 119.0; x += 0.5) {
      on_top.emplace_back(x, 102.0 + 0.45 * k, 2.0);
      above.emplace_back(x, 110.0 + 0.45 * k, 2.2 + 0.05 * std::sin(x));
    }
    shells.push_back(line(on_top, true, 1));
    shells.push_back(line(above, true, 2));
  }
  add_nonplanar_layer(layers, shells);
  const std::vector<HeadCollision> collisions = check_head_collisions(layers, ultimaker2(), HeadCheckOptions{});
  EXPECT_TRUE(collisions.empty()) << collisions.size() << " collisions, first: "
                                  << (collisions.empty() ? "" : collisions.front().link) << " at tip z "
                                  << (collisions.empty() ? 0.0 : collisions.front().tip_mm.z());
}

TEST(HeadCollisionCheck, NozzleDippingIntoMaterialIsACollision) {
  // The tip zone excuses only the tip: a nozzle 1 mm deep in the slab collides.
  std::vector<LayerToolpaths> layers = planar_block(Vec2(100, 100), Vec2(120, 120), 10);
  add_nonplanar_layer(layers, {line({Vec3(105, 110, 1.0), Vec3(115, 110, 1.0)}, true, 4)});
  const std::vector<HeadCollision> collisions = check_head_collisions(layers, ultimaker2(), HeadCheckOptions{});
  EXPECT_EQ(links_of(collisions).count("nozzle"), 1u) << "the nozzle cone inside the slab";
}

TEST(HeadCollisionCheck, NoToolpathsNoCollision) {
  EXPECT_TRUE(check_head_collisions({}, ultimaker2(), HeadCheckOptions{}).empty());
}

TEST(HeadCollisionCheck, NonplanarPathOverAnEmptyVolumeIsNoCollision) {
  std::vector<LayerToolpaths> layers;
  add_nonplanar_layer(layers, {path_along_y(20.0, 0)});
  EXPECT_TRUE(check_head_collisions(layers, ultimaker2(), HeadCheckOptions{}).empty());
}

TEST(HeadCollisionCheck, PlanarPrintNeedsNoCheck) {
  EXPECT_TRUE(check_head_collisions(planar_block(kWallMin, kWallMax, 20), ultimaker2(), HeadCheckOptions{}).empty());
}

TEST(HeadCollisionCheck, SavesTheWholePrintedVolume) {
  testing::TempFolder folder;
  std::vector<LayerToolpaths> layers = planar_block(kWallMin, kWallMax, 10);
  add_nonplanar_layer(layers, {path_along_y(150.0, 3)});
  HeadCheckOptions options;
  options.save_volume_bt = folder.file("volume.bt");
  check_head_collisions(layers, ultimaker2(), options);
  octomap::OcTree read(options.save_volume_bt);
  ASSERT_GT(read.size(), 0u) << options.save_volume_bt;
  double min_x, min_y, min_z, max_x, max_y, max_z;
  read.getMetricMin(min_x, min_y, min_z);
  read.getMetricMax(max_x, max_y, max_z);
  EXPECT_LE(min_z, 0.25) << "the saved volume reaches down to the bed, below the check's floor";
  EXPECT_GE(max_x, 150.0) << "the saved volume holds the nonplanar path";
}

// Real toolpaths: the thesis models sliced with the cone check only, then the URDF check on
// them; prints the check's time next to the planar slicing time (speed is measured, not
// asserted). Whatever it finds must name a link and a layer that exist.
TEST(HeadCollisionCheck, RunsOnTheThesisModelsAndReportsItsTime) {
  struct Model {
    std::string name;
    TriangleMesh mesh;
  };
  // The sin-cos waves (models::make_sincos_waves(40, 2, 5, 40, 40)) take seconds: see bench/.
  const std::vector<Model> models = {{"quarter sphere", models::make_quarter_sphere(20.0, 3800)}};
  PrintConfig nonplanar_config, planar_config;
  nonplanar_config.collision_model = CollisionModel::Cone;
  planar_config.nonplanar_layers = false;
  for (const Model& m : models) {
    const SliceResult planar = Slicer(planar_config).plan(m.mesh);
    const SliceResult nonplanar = Slicer(nonplanar_config).plan(m.mesh);
    std::size_t nonplanar_paths = 0;
    for (const LayerToolpaths& layer : nonplanar.toolpaths)
      for (const ExtrusionPath& path : layer.paths) nonplanar_paths += path.nonplanar ? 1 : 0;
    const auto started = std::chrono::steady_clock::now();
    const std::vector<HeadCollision> collisions =
        check_head_collisions(nonplanar.toolpaths, ultimaker2(), HeadCheckOptions{});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::cout << "[ measured ] " << m.name << ": head check " << seconds * 1000.0 << " ms over " << nonplanar_paths
              << " nonplanar paths (planar slicing " << planar.slicing_time_s * 1000.0 << " ms), "
              << collisions.size() << " collision(s)";
    for (const HeadCollision& c : collisions)
      std::cout << "\n    " << c.link << " layer " << c.layer << " tip (" << c.tip_mm.transpose() << ") contact ("
                << c.contact_mm.transpose() << ")" << (c.during_travel ? " travelling" : "");
    std::cout << "\n";
    EXPECT_GT(nonplanar_paths, 0u) << m.name << " has nonplanar shells to check";
    for (const HeadCollision& c : collisions) {
      EXPECT_FALSE(c.link.empty());
      EXPECT_GE(c.layer, 0);
      EXPECT_LT(c.layer, static_cast<int>(nonplanar.toolpaths.size()));
    }
  }
}

}  // namespace
}  // namespace nps
