// The printed volume as an OctoMap: beads of extrusion marked as occupied voxels, in mm.
#include "nonplanar_slicer/collision/printed_volume.hpp"

#include <algorithm>
#include <cmath>

#include "nonplanar_slicer/common/error.hpp"

namespace nps {

namespace {

// Samples stop this far inside the bead box, so a bead whose face lies exactly on a voxel
// boundary (layer tops at multiples of the resolution) does not mark the voxel beyond it.
constexpr double kInsetMm = 1e-6;

// The number of steps of at most 'max_step' that cover 'length' (at least one).
int step_count(double length, double max_step) {
  return std::max(1, static_cast<int>(std::ceil(length / max_step)));
}

}  // namespace

PrintedVolume::PrintedVolume(double resolution_mm)
    : resolution_mm_(resolution_mm), tree_(std::make_shared<octomap::OcTree>(resolution_mm)) {
  if (!(resolution_mm > 0.0)) {
    throw InputError("printed volume resolution " + std::to_string(resolution_mm) +
                     " mm: must be a positive voxel edge in mm");
  }
}

void PrintedVolume::add_extrusion(const Vec3& from, const Vec3& to, double width_mm, double height_mm) {
  if (!(width_mm > 0.0) || !(height_mm > 0.0)) return;
  // The box runs along the segment; its width is horizontal and across the segment's XY
  // direction (X when the segment is vertical), its height straight down from the tip.
  const Vec3 along = to - from;
  Vec2 dir_xy = along.head<2>();
  dir_xy = dir_xy.norm() > 1e-9 ? Vec2(dir_xy.normalized()) : Vec2(0.0, 1.0);
  const Vec3 across(dir_xy.y(), -dir_xy.x(), 0.0);

  // Steps of at most half a voxel reach every voxel the box overlaps.
  const double max_step = 0.5 * resolution_mm_;
  const double length = along.norm();
  const double run = std::max(0.0, length - 2.0 * kInsetMm);
  const int n_along = run > 0.0 ? step_count(run, max_step) : 0;
  const Vec3 start = length > 0.0 ? Vec3(from + along * (kInsetMm / length)) : from;
  const Vec3 step = length > 0.0 ? Vec3(along * (run / length)) : Vec3::Zero();
  const double half_width = 0.5 * width_mm - kInsetMm;
  const double depth = height_mm - 2.0 * kInsetMm;
  const int n_across = step_count(2.0 * half_width, max_step);
  const int n_down = step_count(depth, max_step);

  octomap::OcTreeKey last_key;
  bool have_last = false;
  for (int i = 0; i <= n_along; ++i) {
    const Vec3 centre = n_along > 0 ? Vec3(start + step * (static_cast<double>(i) / n_along)) : start;
    for (int j = 0; j <= n_across; ++j) {
      const Vec3 side = centre + across * (-half_width + 2.0 * half_width * j / n_across);
      for (int k = 0; k <= n_down; ++k) {
        const double z = side.z() - kInsetMm - depth * k / n_down;
        octomap::OcTreeKey key;
        if (!tree_->coordToKeyChecked(side.x(), side.y(), z, key)) continue;  // off the key space
        // Neighbouring samples mostly fall into the same voxel: skip the repeat lookup.
        if (have_last && key == last_key) continue;
        last_key = key;
        have_last = true;
        const octomap::OcTreeNode* before = tree_->search(key);
        if (before != nullptr && tree_->isNodeOccupied(before)) continue;
        // Lazy: inner nodes are brought up to date once, in tree(), not per voxel.
        tree_->updateNode(key, true, /*lazy_eval=*/true);
        ++occupied_voxels_;
        dirty_ = true;
      }
    }
  }
}

std::shared_ptr<const octomap::OcTree> PrintedVolume::tree() {
  if (dirty_) {
    tree_->updateInnerOccupancy();
    dirty_ = false;
  }
  return tree_;
}

PrintedVolumeCubes PrintedVolume::cubes(double edge_mm, std::size_t max_cubes) {
  PrintedVolumeCubes out;
  if (empty()) return out;
  tree();  // inner nodes carry the occupancy of their children
  const int max_depth = static_cast<int>(tree_->getTreeDepth());
  int levels_up = std::max(0, static_cast<int>(std::lround(std::log2(std::max(edge_mm, resolution_mm_) / resolution_mm_))));
  for (; levels_up < max_depth; ++levels_up) {
    out.centres_mm.clear();
    const unsigned depth = static_cast<unsigned>(max_depth - levels_up);
    bool too_many = false;
    for (auto it = tree_->begin_leafs(depth), end = tree_->end_leafs(); it != end; ++it) {
      if (!tree_->isNodeOccupied(*it)) continue;
      if (out.centres_mm.size() == max_cubes) {
        too_many = true;
        break;
      }
      const octomap::point3d c = it.getCoordinate();
      out.centres_mm.emplace_back(c.x(), c.y(), c.z());
    }
    out.edge_mm = resolution_mm_ * std::ldexp(1.0, levels_up);
    if (!too_many) break;
  }
  return out;
}

void PrintedVolume::save_bt(const std::string& path) {
  tree();
  if (!tree_->writeBinary(path)) {
    throw InputError("printed volume file '" + path +
                     "': cannot be written (the folder must exist and be writable)");
  }
}

void PrintedVolume::hide(const std::vector<octomap::OcTreeKey>& keys) {
  // Far below the occupancy threshold: FCL skips the node.
  constexpr float kFreeLogOdds = -4.0f;
  for (const octomap::OcTreeKey& key : keys) {
    const octomap::OcTreeNode* node = tree_->search(key);
    if (node == nullptr || !tree_->isNodeOccupied(node)) continue;
    hidden_.emplace_back(key, node->getLogOdds());
    tree_->setNodeValue(key, kFreeLogOdds, /*lazy_eval=*/false);
  }
}

void PrintedVolume::show_hidden() {
  for (auto it = hidden_.rbegin(); it != hidden_.rend(); ++it) tree_->setNodeValue(it->first, it->second, false);
  hidden_.clear();
}

}  // namespace nps
