// The printhead seen from below: per horizontal offset from the nozzle tip, how high above the
// tip the head's lowest point is. Material higher than that at that offset touches the head.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace nps {

class HeadUnderside {
 public:
  static constexpr float kNone = std::numeric_limits<float>::infinity();

  // An empty underside (no head) over offsets -radius..radius cells of 'cell_mm' in x and y.
  HeadUnderside(double cell_mm, int radius_cells);

  double cell_mm() const { return cell_mm_; }
  int radius_cells() const { return radius_; }
  // The head's lowest point above the tip at offset (dx, dy) cells; kNone where no part is.
  float lowest(int dx, int dy) const {
    if (dx < -radius_ || dx > radius_ || dy < -radius_ || dy > radius_) return kNone;
    return lowest_[index(dx, dy)];
  }
  // lowest(dx, dy) for dx = -radius_cells()..radius_cells(), at [dx + radius_cells()].
  const float* lowest_row(int dy) const { return &lowest_[index(-radius_, dy)]; }
  // Which part of the head is lowest there (an index into part_names()).
  int part(int dx, int dy) const { return part_[index(dx, dy)]; }
  const std::vector<std::string>& part_names() const { return part_names_; }

  // Offsets cover 'side() x side()' cells, row-major from (-radius, -radius); a cell's
  // centre is the offset times cell_mm().
  int side() const { return 2 * radius_ + 1; }
  // Adds (to) a part named 'name' of the head: 'lowest_mm' holds, for the 'columns' x 'rows'
  // offset cells from index (x0, y0) of the side() x side() grid (row-major), the part's lowest
  // point above the tip over each cell (kNone: not there).
  // 'at_centre_mm' (same layout, or empty: 'lowest_mm') holds the part's lowest point on the
  // vertical line through each cell's centre.
  void add_part(const std::string& name, int x0, int y0, int columns, int rows, const std::vector<double>& lowest_mm,
                const std::vector<double>& at_centre_mm = {});

  // The underside sampled at the offsets' centres instead of over their cells: for a smooth
  // surface against itself, both known at cell centres (the tip zone stays as set).
  HeadUnderside at_centres() const;

  // The tip prints on what lies just under it: within 'radius_mm' of the tip, material no
  // higher than 'height_mm' above it does not count (the underside there is at least that).
  void set_tip_zone(double radius_mm, double height_mm);

  // The underside for a tip anywhere in its cell against material anywhere in its own: every
  // offset takes the lowest of its 3 x 3 neighbourhood (the tip zone stays as set). Parts that
  // reach down to the tip zone (the cone, the nozzle) stay as they are: they rise smoothly from
  // the tip, and a cell's widening would make them flatter than any slope they print.
  HeadUnderside widened_by_one_cell() const;

  // The largest offset (in cells, Chebyshev) where some part of the head is.
  int reach_cells() const;

 private:
  std::size_t index(int dx, int dy) const {
    return static_cast<std::size_t>(dy + radius_) * static_cast<std::size_t>(2 * radius_ + 1) +
           static_cast<std::size_t>(dx + radius_);
  }
  double cell_mm_;
  int radius_;
  std::vector<float> lowest_;
  std::vector<std::uint8_t> part_;
  std::vector<float> centre_;  // the lowest point on each offset's centre line
  std::vector<std::uint8_t> centre_part_;
  std::vector<std::string> part_names_;
  double tip_radius_mm_ = 0.0, tip_height_mm_ = 0.0;
};

// The thesis's cone: around the tip, the head rises at 'angle_deg' from the horizontal up to
// 'height_mm' (beyond the radius where it reaches that height nothing of the head is modelled).
void add_cone(HeadUnderside& head, double angle_deg, double height_mm);

}  // namespace nps
