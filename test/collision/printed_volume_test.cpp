// Tests of the printed volume: voxel counts of beads, the empty volume, and the .bt file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <octomap/OcTree.h>

#include "nonplanar_slicer/collision/printed_volume.hpp"
#include "support/input_error_expectation.hpp"
#include "support/temp_folder.hpp"

namespace nps {
namespace {

bool occupied_at(PrintedVolume& volume, const Vec3& p) {
  const octomap::OcTreeNode* node = volume.tree()->search(p.x(), p.y(), p.z());
  return node != nullptr && volume.tree()->isNodeOccupied(node);
}

TEST(PrintedVolume, AxisAlignedBeadFillsItsVolumeWithinOneVoxelPerSide) {
  const double r = 0.1, length = 10.0, width = 1.0, height = 0.5;
  PrintedVolume volume(r);
  // Off the voxel grid on purpose, so each side may straddle one more voxel.
  volume.add_extrusion(Vec3(0.03, 0.07, 2.02), Vec3(0.03 + length, 0.07, 2.02), width, height);
  const double nominal = (length / r) * (width / r) * (height / r);
  const double most = (length / r + 1) * (width / r + 1) * (height / r + 1);
  EXPECT_GE(volume.occupied_voxels(), nominal * 0.999) << "a 10 x 1 x 0.5 mm bead at 0.1 mm voxels";
  EXPECT_LE(volume.occupied_voxels(), most * 1.001) << "a 10 x 1 x 0.5 mm bead at 0.1 mm voxels";
  EXPECT_FALSE(volume.empty());
}

TEST(PrintedVolume, DiagonalSlopedBeadFillsAboutItsVolume) {
  const double r = 0.1;
  PrintedVolume volume(r);
  const Vec3 from(1.0, 1.0, 3.0), to(8.0, 6.0, 4.0);
  const double width = 0.8, height = 0.4;
  volume.add_extrusion(from, to, width, height);
  const double nominal = (to - from).norm() * width * height / (r * r * r);
  EXPECT_NEAR(volume.occupied_voxels(), nominal, 0.6 * nominal)
      << "voxels of a 8.7 mm diagonal bead; nominal " << nominal;
  EXPECT_TRUE(occupied_at(volume, 0.5 * (from + to) - Vec3(0, 0, 0.2))) << "inside the bead";
  EXPECT_FALSE(occupied_at(volume, 0.5 * (from + to) + Vec3(0, 0, 0.3))) << "above the tip";
  EXPECT_FALSE(occupied_at(volume, 0.5 * (from + to) + Vec3(0.0, 0.0, -0.65))) << "below the bead";
}

TEST(PrintedVolume, BeadOnVoxelBoundariesDoesNotSpillIntoTheNextVoxel) {
  // Layer tops at multiples of the resolution must not mark the voxel above the top.
  PrintedVolume volume(0.25);
  volume.add_extrusion(Vec3(0.0, 0.125, 0.5), Vec3(5.0, 0.125, 0.5), 0.25, 0.25);
  EXPECT_EQ(volume.occupied_voxels(), 20u) << "5 mm x one voxel x one voxel";
  EXPECT_FALSE(occupied_at(volume, Vec3(2.5, 0.125, 0.6)));
}

TEST(PrintedVolume, RepeatedBeadAddsNoVoxels) {
  PrintedVolume volume(0.25);
  volume.add_extrusion(Vec3(0, 0, 1), Vec3(5, 0, 1), 0.45, 0.2);
  const std::size_t once = volume.occupied_voxels();
  volume.add_extrusion(Vec3(0, 0, 1), Vec3(5, 0, 1), 0.45, 0.2);
  EXPECT_EQ(volume.occupied_voxels(), once) << "voxels are counted once however often printed";
}

TEST(PrintedVolume, EmptyVolumeHasAnEmptyTree) {
  PrintedVolume volume(0.25);
  EXPECT_TRUE(volume.empty());
  EXPECT_EQ(volume.occupied_voxels(), 0u);
  EXPECT_EQ(volume.tree()->size(), 0u);
  volume.add_extrusion(Vec3(0, 0, 1), Vec3(5, 0, 1), 0.0, 0.2);  // no width: nothing printed
  EXPECT_TRUE(volume.empty());
}

TEST(PrintedVolume, BadResolutionIsAnInputError) {
  EXPECT_TRUE(testing::throws_input_error([] { PrintedVolume volume(0.0); }, {"resolution", "positive"}));
}

TEST(PrintedVolume, SavedBtFileReadsBackWithTheSameVoxels) {
  testing::TempFolder folder;
  PrintedVolume volume(0.25);
  volume.add_extrusion(Vec3(0, 0, 1), Vec3(5, 2, 1.5), 0.45, 0.2);
  volume.add_extrusion(Vec3(5, 2, 1.5), Vec3(0, 4, 1.5), 0.45, 0.2);
  const std::string path = folder.file("volume.bt");
  volume.save_bt(path);
  octomap::OcTree read(path);
  EXPECT_DOUBLE_EQ(read.getResolution(), 0.25);
  std::size_t occupied = 0;
  for (auto it = read.begin_leafs(), end = read.end_leafs(); it != end; ++it) {
    if (read.isNodeOccupied(*it)) occupied += static_cast<std::size_t>(std::lround(std::pow(it.getSize() / 0.25, 3)));
  }
  EXPECT_EQ(occupied, volume.occupied_voxels()) << "occupied voxels in " << path;
  // The volume still takes beads after the save (the save prunes the tree).
  volume.add_extrusion(Vec3(0, 6, 1), Vec3(5, 6, 1), 0.45, 0.2);
  EXPECT_GT(volume.occupied_voxels(), occupied);
}

TEST(PrintedVolume, SaveToAMissingFolderNamesThePath) {
  PrintedVolume volume(0.25);
  volume.add_extrusion(Vec3(0, 0, 1), Vec3(5, 0, 1), 0.45, 0.2);
  EXPECT_TRUE(testing::throws_input_error([&] { volume.save_bt("/nonexistent/folder/v.bt"); },
                                          {"/nonexistent/folder/v.bt", "cannot be written"}));
}

TEST(PrintedVolume, DisplayCubesCoverTheBeadsAndGrowWhenThereWouldBeTooMany) {
  PrintedVolume volume(0.25);
  // A 20 mm long bead, 1 mm wide and 1 mm high, on the bed along X from (5, 5).
  volume.add_extrusion(Vec3(5.0, 5.0, 1.0), Vec3(25.0, 5.0, 1.0), 1.0, 1.0);
  const PrintedVolumeCubes cubes = volume.cubes(1.0, 100000);
  EXPECT_DOUBLE_EQ(cubes.edge_mm, 1.0);
  ASSERT_FALSE(cubes.centres_mm.empty());
  for (const Vec3& c : cubes.centres_mm) {
    // Every cube holds some of the bead: its centre is within half an edge of the bead's box.
    EXPECT_GT(c.x(), 5.0 - 0.5);
    EXPECT_LT(c.x(), 25.0 + 0.5);
    EXPECT_NEAR(c.y(), 5.0, 0.5 + 0.5 + 1e-9);
    EXPECT_GT(c.z(), -0.5);
    EXPECT_LT(c.z(), 1.0 + 0.5);
  }
  // Cubes every 1 mm along a 20 mm bead: about 20 (more where the bead straddles cube borders).
  EXPECT_GE(cubes.centres_mm.size(), 20u);
  const PrintedVolumeCubes coarse = volume.cubes(1.0, 10);
  EXPECT_GT(coarse.edge_mm, 1.0);
  EXPECT_LE(coarse.centres_mm.size(), 10u);
  EXPECT_TRUE(PrintedVolume(0.25).cubes(1.0, 10).centres_mm.empty());
}

}  // namespace
}  // namespace nps
