// The volume printed so far, as an OctoMap, filled in print order and queried through FCL.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <octomap/OcTree.h>

#include "nonplanar_slicer/geometry/point.hpp"

namespace nps {

// The printed volume coarsened for display: occupied cubes of one edge length.
struct PrintedVolumeCubes {
  double edge_mm = 0.0;
  std::vector<Vec3> centres_mm;
};

class PrintedVolume {
 public:
  // 'resolution_mm': the voxel edge. The tree works in millimetres.
  explicit PrintedVolume(double resolution_mm);

  // Adds the bead of an extrusion from 'from' to 'to' (nozzle tip positions): a box 'width_mm'
  // wide, reaching 'height_mm' down from the tip, along the segment.
  void add_extrusion(const Vec3& from, const Vec3& to, double width_mm, double height_mm);

  bool empty() const { return occupied_voxels_ == 0; }
  std::size_t occupied_voxels() const { return occupied_voxels_; }
  double resolution_mm() const { return resolution_mm_; }

  // The tree, with inner nodes brought up to date (FCL reads them).
  std::shared_ptr<const octomap::OcTree> tree();
  // The tree as it is: its leaves are right, its inner nodes may lag (enough for search()).
  const octomap::OcTree& leaves() const { return *tree_; }

  // Hides the occupied voxels among 'keys' from queries until show_hidden() (the nozzle's own
  // tip zone during one query); inner nodes follow at once.
  void hide(const std::vector<octomap::OcTreeKey>& keys);
  void show_hidden();

  // The occupied volume as cubes of the voxel edge times the power of two nearest
  // 'edge_mm' (a cube is occupied when any voxel in it is), coarser still when there would be
  // more than 'max_cubes'.
  PrintedVolumeCubes cubes(double edge_mm, std::size_t max_cubes);

  // Writes the tree as a binary .bt file octovis can show; InputError when it cannot.
  void save_bt(const std::string& path);

 private:
  double resolution_mm_;
  std::shared_ptr<octomap::OcTree> tree_;
  std::size_t occupied_voxels_ = 0;
  bool dirty_ = false;
  std::vector<std::pair<octomap::OcTreeKey, float>> hidden_;  // key and its log-odds
};

}  // namespace nps
