// The highest printed Z over a 2D grid, so travel moves can stay above material already printed.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "nonplanar_slicer/geometry/point.hpp"
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"

namespace nps {

// A grid of square cells over the XY area of the toolpaths; each cell keeps the highest Z an
// extrusion reached over it (the nozzle tip, that is the top of the bead). Every answer errs on
// the safe side: a cell counts as touched by a segment when its centre lies within the radius
// plus half the cell diagonal, and a segment is cut into pieces no longer than a cell, each
// piece giving its highest Z to the cells it marks and its lowest Z to the cells it is checked
// against. Outside the grid nothing is printed.
//
// Extrusions reach the grid only when a query needs it: as long as a move stays above the
// highest Z printed anywhere (every travel of a planar print), the answer needs no grid, and
// marking every bead of a planar print would cost more than slicing it.
class PrintedHeightMap {
 public:
  // Covers 'min_xy'..'max_xy' (mm) with cells of 'cell_mm' (grown so the grid stays below
  // kMaxCells cells).
  PrintedHeightMap(const Vec2& min_xy, const Vec2& max_xy, double cell_mm);

  // A map over every point of 'layers', widened by 'margin_mm' on all sides.
  static PrintedHeightMap covering(const std::vector<LayerToolpaths>& layers, double cell_mm,
                                   double margin_mm);

  // Records an extrusion from 'from' to 'to' whose bead reaches 'radius_mm' to each side.
  void add_extrusion(const Vec3& from, const Vec3& to, double radius_mm);

  // Promises that no query will reach below 'z_mm': beads entirely below it are not marked.
  void set_floor(double z_mm) { floor_z_ = z_mm; }

  // The highest printed Z within 'radius_mm' of the XY segment 'from'..'to' (-infinity when
  // nothing is printed there).
  double max_height_near(const Vec3& from, const Vec3& to, double radius_mm);

  // An upper bound of the highest printed Z within 'radius_mm' of the XY segment 'from'..'to',
  // from blocks of kBlockCells x kBlockCells cells over the segment's box grown by the radius:
  // cheap for radii of many cells, where max_height_near would visit every cell.
  double max_height_around(const Vec3& from, const Vec3& to, double radius_mm);

  // True when the straight move 'from'..'to' (Z interpolated along it) is nowhere below the
  // material printed within 'radius_mm' of it.
  bool move_stays_above(const Vec3& from, const Vec3& to, double radius_mm);

  double cell_mm() const { return cell_mm_; }

  static constexpr std::size_t kMaxCells = 8u << 20;
  static constexpr int kBlockCells = 16;

 private:
  // Calls 'visit(row, first column, last column, lowest Z, highest Z)' of each piece of the
  // segment for every run of a row's cells within 'radius_mm' of that piece.
  template <typename Visit>
  void for_each_span_near(const Vec3& from, const Vec3& to, double radius_mm, Visit visit) const;
  // Marks the extrusions recorded since the last query.
  void mark_pending();

  struct Bead {
    Vec3 from, to;
    double radius_mm;
  };
  std::vector<Bead> pending_;
  double highest_ = -std::numeric_limits<double>::infinity();  // over everything recorded
  double floor_z_ = -std::numeric_limits<double>::infinity();

  Vec2 origin_;  // lower corner of cell (0, 0)
  double cell_mm_;
  int columns_;
  int rows_;
  std::vector<double> height_;  // row-major, -infinity where nothing is printed
  int block_columns_ = 0;
  std::vector<double> block_max_;  // the highest of each block of kBlockCells x kBlockCells
};

}  // namespace nps
