// The URDF printhead against the printed volume, along nonplanar paths and the travels into them.
#include "nonplanar_slicer/collision/head_collision_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include "nonplanar_slicer/collision/fcl_geometry.hpp"
#include "nonplanar_slicer/collision/printed_volume.hpp"
#include "nonplanar_slicer/common/error.hpp"
#include "shape_underside.hpp"
#include "top_height_grid.hpp"

namespace nps {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// The tip never goes below the lowest nonplanar point; beads whose top is this much lower
// still enter the volume, for rounding and for the voxels a bead reaches past its top.
constexpr double kFloorMarginMm = 1.0;
// Travels the G-code makes straight (PrintConfig's default retract_before_travel_mm); longer
// ones rise vertically, cross, and come down.
constexpr double kStraightTravelMaxMm = 2.0;
// A lifted travel stays this far above higher material it crosses (as the G-code does).
constexpr double kTravelClearanceMm = 0.2;
constexpr double kTravelNozzleRadiusMm = 0.2;  // half the default nozzle diameter
// Cells of the coarse height grid that culls link boxes: a head-sized lookup stays cheap.
constexpr double kCoarseCellMm = 1.0;
constexpr double kGridMarginMm = 2.0;
// How far below a bead's top the printed volume's highest voxel sample lies.
constexpr double kTopInsetMm = 1e-6;
// Resolution of a shape's underside grid, in cells per voxel edge.
constexpr double kUndersideCellsPerVoxel = 4.0;

// The underside of a shape relative to the nozzle tip: per square cell (tip-relative, of the
// voxel size), the lowest Z of the shape above it (+infinity where the shape is not). Material
// whose top stays below it cannot touch the shape, whatever FCL would answer.
struct Underside {
  bool valid = false;
  Eigen::Isometry3d relative = Eigen::Isometry3d::Identity();  // shape pose minus the tip
  Vec2 min_xy = Vec2::Zero();
  double cell_mm = 1.0;
  int columns = 0, rows = 0;
  std::vector<double> lowest;
  // The lowest over every window of 'window' x 'window' cells, by the window's first cell
  // (offset by window - 1, so windows that start off the grid have a slot too): a voxel column
  // then costs one lookup instead of one per cell it covers.
  int window = 1;
  std::vector<double> lowest_in_window;

  double at(int c, int r) const {
    if (c < 0 || r < 0 || c >= columns || r >= rows) return kInf;
    return lowest[static_cast<std::size_t>(r) * columns + c];
  }
  double lowest_from(int c, int r) const {
    c += window - 1;
    r += window - 1;
    const int wc = columns + window - 1, wr = rows + window - 1;
    if (c < 0 || r < 0 || c >= wc || r >= wr) return kInf;
    return lowest_in_window[static_cast<std::size_t>(r) * wc + c];
  }
};

// Fills 'u.lowest_in_window' for windows of 'window' cells a side: first along rows, then
// along columns (a minimum separates).
void fill_windows(Underside& u, int window) {
  u.window = window;
  const int wc = u.columns + window - 1, wr = u.rows + window - 1;
  std::vector<double> along_x(static_cast<std::size_t>(wc) * u.rows, kInf);
  for (int r = 0; r < u.rows; ++r)
    for (int c = 0; c < wc; ++c) {
      double low = kInf;
      for (int k = 0; k < window; ++k) low = std::min(low, u.at(c - (window - 1) + k, r));
      along_x[static_cast<std::size_t>(r) * wc + c] = low;
    }
  u.lowest_in_window.assign(static_cast<std::size_t>(wc) * wr, kInf);
  for (int r = 0; r < wr; ++r)
    for (int c = 0; c < wc; ++c) {
      double low = kInf;
      for (int k = 0; k < window; ++k) {
        const int rr = r - (window - 1) + k;
        if (rr >= 0 && rr < u.rows) low = std::min(low, along_x[static_cast<std::size_t>(rr) * wc + c]);
      }
      u.lowest_in_window[static_cast<std::size_t>(r) * wc + c] = low;
    }
}

// The underside of 'object' placed with the tip at the origin; meshes cell by cell, other
// shapes as their box's bottom. Too wide a shape gets none (its lookup would cost more than
// the coarse cull saves).
Underside make_underside(const fcl::CollisionObjectd& object, double cell_mm, double voxel_mm) {
  constexpr int kMaxCells = 1 << 16;
  Underside u;
  const fcl::AABBd box = placed_box(object);
  u.cell_mm = cell_mm;
  u.min_xy = Vec2(box.min_.x(), box.min_.y());
  u.columns = static_cast<int>(std::ceil((box.max_.x() - box.min_.x()) / cell_mm)) + 1;
  u.rows = static_cast<int>(std::ceil((box.max_.y() - box.min_.y()) / cell_mm)) + 1;
  if (u.columns * u.rows > kMaxCells) return u;
  u.relative = object.getTransform();
  // Other shapes cover their whole box, so the whole grid (one cell wider) takes the box's bottom.
  const CellPatch patch = lowest_over_cells(object, u.min_xy, cell_mm, u.columns, u.rows);
  const bool mesh = dynamic_cast<const fcl::BVHModel<fcl::OBBRSSd>*>(object.collisionGeometry().get()) != nullptr;
  u.lowest.assign(static_cast<std::size_t>(u.columns) * u.rows, mesh ? kInf : box.min_.z());
  for (int r = 0; r < patch.rows; ++r)
    for (int c = 0; c < patch.columns; ++c)
      u.lowest[static_cast<std::size_t>(r + patch.r0) * u.columns + (c + patch.c0)] =
          patch.lowest[static_cast<std::size_t>(r) * patch.columns + c];
  // A voxel column spans voxel / cell_mm cells, one more where it straddles a cell border, and
  // one more for rounding: the window errs on the low (safe) side.
  fill_windows(u, static_cast<int>(std::ceil(voxel_mm / cell_mm - 1e-9)) + 2);
  u.valid = true;
  return u;
}

// The square column 'lo'..'lo' + 'side' comes within 'radius' of the tip horizontally.
bool column_within(const Vec2& lo, double side, const Vec3& tip, double radius) {
  const Vec2 nearest = tip.head<2>().cwiseMax(lo).cwiseMin(lo + Vec2::Constant(side));
  return (nearest - tip.head<2>()).norm() <= radius;
}

// One collision shape of a link, as an FCL object placed anew at each nozzle position.
struct ShapeObject {
  std::size_t link = 0;
  Eigen::Isometry3d origin;  // in the link frame
  std::unique_ptr<fcl::CollisionObjectd> object;
  bool reaches_tip_zone = false;  // only such shapes need the tip zone set aside
  Underside underside;
};

struct TipSample {
  Vec3 tip;
  bool during_travel = false;
};

// Nozzle positions every 'spacing' along the polyline 'points', the last point included.
void sample_polyline(const std::vector<Vec3>& points, double spacing, bool during_travel,
                     std::vector<TipSample>& out) {
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Vec3 d = points[i + 1] - points[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / spacing)));
    for (int k = 0; k < n; ++k) out.push_back({points[i] + d * (static_cast<double>(k) / n), during_travel});
  }
  if (!points.empty()) out.push_back({points.back(), during_travel});
}

// The lowest point of any nonplanar path (+infinity: none).
double lowest_nonplanar_z(const std::vector<LayerToolpaths>& layers) {
  double lowest = kInf;
  for (const LayerToolpaths& layer : layers)
    for (const ExtrusionPath& path : layer.paths)
      if (path.nonplanar)
        for (const Vec3& p : path.points) lowest = std::min(lowest, p.z());
  return lowest;
}

// The walk through the print: the volume, its bounds and height grids, and the head's objects.
class HeadCheck {
 public:
  HeadCheck(const std::vector<LayerToolpaths>& layers, const PrinterModel& printer, const HeadCheckOptions& options)
      : printer_(printer),
        options_(options),
        volume_(options.voxel_mm),
        coarse_(grid_covering(layers, kCoarseCellMm)),
        fine_(grid_covering(layers, options.voxel_mm)),
        voxel_object_(std::make_unique<fcl::CollisionObjectd>(
            std::make_shared<fcl::Boxd>(options.voxel_mm, options.voxel_mm, options.voxel_mm))) {
    const std::vector<PrinterLink>& links = printer.links();
    // Shapes follow the tip rigidly on a Cartesian printer: look at them once, tip at 0.
    const std::vector<Eigen::Isometry3d> poses = printer.link_poses(Vec3::Zero());
    for (std::size_t l = 0; l < links.size(); ++l) {
      for (const CollisionShape& shape : links[l].shapes) {
        ShapeObject s;
        s.link = l;
        s.origin = shape.origin;
        s.object = std::make_unique<fcl::CollisionObjectd>(to_fcl_geometry(shape));
        s.object->setTransform(poses[l] * shape.origin);
        const fcl::AABBd box = placed_box(*s.object);
        const double dx = std::max({box.min_.x(), -box.max_.x(), 0.0});
        const double dy = std::max({box.min_.y(), -box.max_.y(), 0.0});
        s.reaches_tip_zone = box.min_.z() <= options.tip_clearance_height_mm &&
                             std::hypot(dx, dy) <= options.tip_clearance_radius_mm;
        // Finer than the voxels: over a voxel column the underside is then the lowest of a few
        // small cells, not of four voxel-sized ones, and far fewer near misses reach FCL.
        s.underside = make_underside(*s.object, options.voxel_mm / kUndersideCellsPerVoxel, options.voxel_mm);
        shapes_.push_back(std::move(s));
      }
    }
    // Shapes that stay clear of the tip zone first: they answer without contact lists, and a
    // position that collides needs only one colliding shape.
    std::stable_sort(shapes_.begin(), shapes_.end(), [](const ShapeObject& a, const ShapeObject& b) {
      return !a.reaches_tip_zone && b.reaches_tip_zone;
    });
  }

  void add_path(const ExtrusionPath& path, const LayerToolpaths& layer, double floor_z) {
    const double height = path.height_mm > 0.0 ? path.height_mm : layer.height_mm;
    // Voxels reach up to one voxel past the bead's sides: the grids count that in.
    const double reach = 0.5 * path.width_mm + options_.voxel_mm;
    for (std::size_t i = 0; i + 1 < path.points.size(); ++i) {
      const Vec3& a = path.points[i];
      const Vec3& b = path.points[i + 1];
      // Material entirely below the floor can never reach the head: keep it out of the tree.
      if (std::max(a.z(), b.z()) < floor_z) continue;
      volume_.add_extrusion(a, b, path.width_mm, height);
      coarse_.add(a, b, reach);
      fine_.add(a, b, reach);
      material_.extend(a.cwiseMin(b) - Vec3(reach, reach, height + options_.voxel_mm));
      material_.extend(a.cwiseMax(b) + Vec3(reach, reach, options_.voxel_mm));
    }
  }

  // The way the G-code travels from 'from' to the start 'to' of a path of a layer at 'layer_z'.
  std::vector<Vec3> travel_legs(const Vec3& from, const Vec3& to, double layer_z) const {
    if ((to - from).norm() <= kStraightTravelMaxMm) return {from, to};
    double cruise = std::max(to.z(), layer_z);
    const double highest = fine_.max_near(from, to, kTravelNozzleRadiusMm);
    if (highest > std::max(cruise, from.z())) cruise = highest + kTravelClearanceMm;
    const double safe = std::max(from.z(), cruise);
    return {from, Vec3(from.x(), from.y(), safe), Vec3(to.x(), to.y(), safe), to};
  }

  // Tests 'samples' against the volume as it is now; appends at most one collision per link.
  void check(const std::vector<TipSample>& samples, const ExtrusionPath& path, const LayerToolpaths& layer,
             std::vector<HeadCollision>& out) {
    if (volume_.empty() || samples.empty()) return;  // FCL must not see an empty tree
    std::vector<int> hit_of_link(printer_.links().size(), -1);  // index into 'out'
    for (const TipSample& sample : samples) {
      // Nothing printed reaches up to the tip: no link can touch it.
      if (coarse_.highest() + options_.voxel_mm < sample.tip.z()) continue;
      const std::vector<Eigen::Isometry3d> poses = printer_.link_poses(sample.tip);
      for (ShapeObject& s : shapes_) {
        Vec3 contact;
        if (!collides(s, poses[s.link], sample.tip, contact)) continue;
        int& hit = hit_of_link[s.link];
        if (hit >= 0) {
          std::vector<Vec3>& tips = out[hit].all_tips_mm;
          if (tips.back() != sample.tip) tips.push_back(sample.tip);
          break;  // one colliding link marks the position; the others need not be asked
        }
        HeadCollision c;
        c.surface_id = path.surface_id;
        c.layer = layer.index;
        c.link = printer_.links()[s.link].name;
        c.tip_mm = sample.tip;
        c.contact_mm = contact;
        c.during_travel = sample.during_travel;
        c.all_tips_mm.push_back(sample.tip);
        hit = static_cast<int>(out.size());
        out.push_back(std::move(c));
        break;
      }
    }
  }

  PrintedVolume& volume() { return volume_; }
 private:
  static TopHeightGrid grid_covering(const std::vector<LayerToolpaths>& layers, double cell_mm) {
    BoundingBox3 box;
    for (const LayerToolpaths& layer : layers)
      for (const ExtrusionPath& path : layer.paths)
        for (const Vec3& p : path.points) box.extend(p);
    if (box.empty()) return TopHeightGrid(Vec2::Zero(), Vec2::Zero(), cell_mm);
    return TopHeightGrid(box.min.head<2>() - Vec2::Constant(kGridMarginMm),
                         box.max.head<2>() + Vec2::Constant(kGridMarginMm), cell_mm);
  }

  // True when shape 's' of a link at 'link_pose' touches material outside the tip zone of
  // 'tip'; 'contact' is then a point of that material.
  bool collides(ShapeObject& s, const Eigen::Isometry3d& link_pose, const Vec3& tip, Vec3& contact) {
    const Eigen::Isometry3d pose = link_pose * s.origin;
    s.object->setTransform(pose);
    const fcl::AABBd box = placed_box(*s.object);
    // The octree's own box is its whole key space, so cull by the material's bounds and by the
    // highest bead top under the shape's box first.
    for (int k = 0; k < 3; ++k) {
      if (box.max_[k] < material_.min[k] || box.min_[k] > material_.max[k]) return false;
    }
    const double voxel = options_.voxel_mm;
    if (coarse_.max_in(Vec2(box.min_.x(), box.min_.y()), Vec2(box.max_.x(), box.max_.y())) + voxel < box.min_.z())
      return false;
    if (underside_applies(s, pose, tip)) return voxels_touch(s, tip, contact);

    // Inner nodes up to date before FCL walks them; only here, because most shapes never get
    // this far and the refresh walks the whole tree.
    tree_ = volume_.tree();
    if (!octree_) octree_ = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::OcTreed>(tree_));
    fcl::CollisionRequestd request(1, true);
    fcl::CollisionResultd result;
    if (s.reaches_tip_zone) free_tip_zone(tip);
    fcl::collide(s.object.get(), octree_.get(), request, result);
    if (s.reaches_tip_zone) restore_tip_zone();
    if (!result.isCollision()) return false;
    contact = result.getContact(0).pos;
    return true;
  }

  // The underside of 's' holds at 'pose' only while the shape follows the tip by a pure
  // translation (always, on a Cartesian printer).
  static bool underside_applies(const ShapeObject& s, const Eigen::Isometry3d& pose, const Vec3& tip) {
    const Underside& u = s.underside;
    return u.valid && (pose.linear() - u.relative.linear()).norm() <= 1e-9 &&
           (pose.translation() - tip - u.relative.translation()).norm() <= 1e-9;
  }

  // The shape against the printed voxels under it, for a shape with an underside: column by
  // column, only voxels above the shape's lowest point over the column can touch it, and only
  // those outside the tip zone count. Each such occupied voxel goes to FCL as a box (exact, as
  // the octree query would test it), so a walk of the whole tree from its root is saved.
  bool voxels_touch(const ShapeObject& s, const Vec3& tip, Vec3& contact) {
    const Underside& u = s.underside;
    const double voxel = options_.voxel_mm;
    const double zone_radius = options_.tip_clearance_radius_mm;
    const double zone_top = tip.z() + options_.tip_clearance_height_mm;
    // The tip zone's voxels: from the one under the tip's own up to the one holding zone_top.
    const double zone_bottom = (std::floor(tip.z() / voxel) - 1.0) * voxel;
    const octomap::OcTree& tree = volume_.leaves();
    const Vec2 lo = tip.head<2>() + u.min_xy, hi = lo + Vec2(u.columns, u.rows) * u.cell_mm;
    for (int r = fine_.row(lo.y()); r <= fine_.row(hi.y()); ++r) {
      for (int c = fine_.column(lo.x()); c <= fine_.column(hi.x()); ++c) {
        const double top = fine_.top(c, r);
        if (top == -kInf) continue;
        const Vec2 column_min = fine_.cell_min(c, r);
        // The underside over this column: the shape's cells it overlaps (tip-relative).
        const Vec2 cell_lo = column_min - tip.head<2>() - u.min_xy;
        const double underside = tip.z() + u.lowest_from(static_cast<int>(std::floor(cell_lo.x() / u.cell_mm)),
                                                         static_cast<int>(std::floor(cell_lo.y() / u.cell_mm)));
        // The voxel holding the bead's top ends at the next voxel boundary above it.
        const double top_voxel = std::floor((top - kTopInsetMm) / voxel);
        if ((top_voxel + 1.0) * voxel <= underside) continue;
        const bool in_zone_column = column_within(column_min, voxel, tip, zone_radius);
        if (in_zone_column && top <= zone_top) continue;
        for (double k = std::floor(underside / voxel); k <= top_voxel; k += 1.0) {
          const double bottom = k * voxel;
          if (in_zone_column && bottom >= zone_bottom - 1e-9 && bottom <= zone_top) continue;
          const Vec3 centre(column_min.x() + 0.5 * voxel, column_min.y() + 0.5 * voxel, bottom + 0.5 * voxel);
          octomap::OcTreeKey key;
          if (!tree.coordToKeyChecked(centre.x(), centre.y(), centre.z(), key)) continue;
          const octomap::OcTreeNode* node = tree.search(key);
          if (node == nullptr || !tree.isNodeOccupied(node)) continue;
          voxel_object_->setTransform(Eigen::Isometry3d(Eigen::Translation3d(centre)));
          fcl::CollisionRequestd request(1, true);
          fcl::CollisionResultd result;
          fcl::collide(s.object.get(), voxel_object_.get(), request, result);
          if (!result.isCollision()) continue;
          contact = result.getContact(0).pos;
          return true;
        }
      }
    }
    return false;
  }

  // Hides, for one query, the occupied voxels the nozzle may touch in the tip zone: in a
  // column within the zone radius, and with their bottom no higher than the zone's top.
  void free_tip_zone(const Vec3& tip) {
    const double voxel = options_.voxel_mm;
    const double radius = options_.tip_clearance_radius_mm;
    const octomap::OcTree& tree = *tree_;
    const int reach = static_cast<int>(std::ceil(radius / voxel)) + 1;
    const double zone_top = tip.z() + options_.tip_clearance_height_mm;
    std::vector<octomap::OcTreeKey> keys;
    for (double z = tip.z() - voxel; z < zone_top + voxel; z += voxel) {
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dx = -reach; dx <= reach; ++dx) {
          octomap::OcTreeKey key;
          if (!tree.coordToKeyChecked(tip.x() + dx * voxel, tip.y() + dy * voxel, z, key)) continue;
          const octomap::point3d centre = tree.keyToCoord(key);
          if (centre.z() - 0.5 * voxel > zone_top) continue;
          if (!column_within(Vec2(centre.x() - 0.5 * voxel, centre.y() - 0.5 * voxel), voxel, tip, radius)) continue;
          keys.push_back(key);
        }
      }
    }
    volume_.hide(keys);
  }

  void restore_tip_zone() { volume_.show_hidden(); }

  const PrinterModel& printer_;
  const HeadCheckOptions& options_;
  PrintedVolume volume_;
  TopHeightGrid coarse_;  // culls link boxes
  TopHeightGrid fine_;    // voxel columns: undersides, travel heights
  BoundingBox3 material_;  // of the voxels in the volume
  std::vector<ShapeObject> shapes_;
  std::shared_ptr<const octomap::OcTree> tree_;
  std::unique_ptr<fcl::CollisionObjectd> octree_;
  std::unique_ptr<fcl::CollisionObjectd> voxel_object_;  // one voxel, moved to each one tested
};

}  // namespace

std::vector<HeadCollision> check_head_collisions(const std::vector<LayerToolpaths>& layers,
                                                 const PrinterModel& printer,
                                                 const HeadCheckOptions& options,
                                                 PrintedVolumeCubes* volume_cubes) {
  if (!(options.sample_spacing_mm > 0.0)) {
    throw InputError("head check sample spacing " + std::to_string(options.sample_spacing_mm) +
                     " mm: must be positive");
  }
  std::vector<HeadCollision> collisions;
  const double lowest = lowest_nonplanar_z(layers);
  const bool save = !options.save_volume_bt.empty();
  if (lowest == kInf && !save) return collisions;  // no nonplanar path: nothing to check
  // A saved volume shows the whole print; the check alone needs only what can reach the head.
  const double floor_z = save ? -kInf : lowest - kFloorMarginMm;

  HeadCheck check(layers, printer, options);
  Vec3 position = Vec3::Zero();
  bool position_known = false;
  std::vector<TipSample> samples;
  for (const LayerToolpaths& layer : layers) {
    // The layer change lifts the head to the layer before the first travel.
    if (position_known) position.z() = std::max(position.z(), layer.z_mm);
    for (const ExtrusionPath& path : layer.paths) {
      if (path.points.size() < 2) continue;  // the G-code prints nothing for it
      if (path.nonplanar) {
        samples.clear();
        if (options.check_travel && position_known) {
          sample_polyline(check.travel_legs(position, path.points.front(), layer.z_mm),
                          options.sample_spacing_mm, true, samples);
        }
        sample_polyline(path.points, options.sample_spacing_mm, false, samples);
        // Every sample against the volume before the path: its own beads come after.
        check.check(samples, path, layer, collisions);
      }
      check.add_path(path, layer, floor_z);
      position = path.points.back();
      position_known = true;
    }
  }
  if (save) check.volume().save_bt(options.save_volume_bt);
  if (volume_cubes && options.volume_cube_mm > 0.0)
    *volume_cubes = check.volume().cubes(options.volume_cube_mm, options.volume_max_cubes);
  return collisions;
}

}  // namespace nps
