// The printhead seen from below: per horizontal offset from the nozzle tip, how high above the
// tip the head's lowest point is. Material higher than that at that offset touches the head.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace nps {

// A rectangle of offsets from the tip, in cells: dx = x0..x1, dy = y0..y1 (empty when x1 < x0).
struct OffsetBox {
  int x0 = 0, x1 = -1, y0 = 0, y1 = -1;

  static OffsetBox square(int radius) { return {-radius, radius, -radius, radius}; }
  bool empty() const { return x1 < x0 || y1 < y0; }
  bool contains(int dx, int dy) const { return dx >= x0 && dx <= x1 && dy >= y0 && dy <= y1; }
  int columns() const { return empty() ? 0 : x1 - x0 + 1; }
  int rows() const { return empty() ? 0 : y1 - y0 + 1; }
  // The farthest offset's Chebyshev distance from the tip (-1: empty).
  int extent() const;
  OffsetBox united(const OffsetBox& other) const;
  OffsetBox intersected(const OffsetBox& other) const;
};

class HeadUnderside {
 public:
  static constexpr float kNone = std::numeric_limits<float>::infinity();

  // An empty underside (no head) over the offsets of 'box', which stays within 'limit'
  // (widened_by_one_cell grows it, up to 'limit'); cells of 'cell_mm' in x and y.
  // The head's parts are mostly much narrower one way than the other (a gantry rod along x, a
  // carriage): a box around them, not a square, keeps the offsets few.
  HeadUnderside(double cell_mm, const OffsetBox& box, const OffsetBox& limit);
  // Over the offsets -radius..radius cells in x and y.
  HeadUnderside(double cell_mm, int radius_cells)
      : HeadUnderside(cell_mm, OffsetBox::square(radius_cells), OffsetBox::square(radius_cells)) {}

  double cell_mm() const { return cell_mm_; }
  const OffsetBox& box() const { return box_; }
  // The head's lowest point above the tip at offset (dx, dy) cells; kNone where no part is.
  float lowest(int dx, int dy) const { return box_.contains(dx, dy) ? lowest_[index(dx, dy)] : kNone; }
  // lowest(dx, dy) for dx = box().x0..box().x1, at [dx - box().x0]; dy within the box.
  const float* lowest_row(int dy) const { return &lowest_[index(box_.x0, dy)]; }
  // Which part of the head is lowest there (an index into part_names()); (dx, dy) in the box.
  int part(int dx, int dy) const { return part_[index(dx, dy)]; }
  const std::vector<std::string>& part_names() const { return part_names_; }

  // Adds (to) a part named 'name' of the head: 'lowest_mm' holds, for the 'columns' x 'rows'
  // offsets from (dx0, dy0) (row-major), the part's lowest point above the tip over each cell
  // (kNone: not there); offsets outside box() are left out.
  // 'at_centre_mm' (same layout, or empty: 'lowest_mm') holds the part's lowest point on the
  // vertical line through each cell's centre.
  void add_part(const std::string& name, int dx0, int dy0, int columns, int rows, const std::vector<double>& lowest_mm,
                const std::vector<double>& at_centre_mm = {});

  // The underside sampled at the offsets' centres instead of over their cells: for a smooth
  // surface against itself, both known at cell centres (the tip zone stays as set). It keeps
  // no centre lines of its own: parts are not added to it.
  HeadUnderside at_centres() const;

  // The tip prints on what lies just under it: within 'radius_mm' of the tip, material no
  // higher than 'height_mm' above it does not count (the underside there is at least that).
  void set_tip_zone(double radius_mm, double height_mm);

  // The underside for a tip anywhere in its cell against material anywhere in its own: every
  // offset takes the lowest of its 3 x 3 neighbourhood (the tip zone stays as set). Parts that
  // reach down to the tip zone (the cone, the nozzle) stay as they are: they rise smoothly from
  // the tip, and a cell's widening would make them flatter than any slope they print.
  // The box grows by a cell (within the limit); like at_centres(), it takes no more parts.
  HeadUnderside widened_by_one_cell() const;

  // The largest offset (in cells, Chebyshev) where some part of the head is.
  int reach_cells() const;

 private:
  HeadUnderside(double cell_mm, const OffsetBox& box, const OffsetBox& limit, bool with_centres);
  std::size_t index(int dx, int dy) const {
    return static_cast<std::size_t>(dy - box_.y0) * static_cast<std::size_t>(box_.columns()) +
           static_cast<std::size_t>(dx - box_.x0);
  }
  double cell_mm_;
  OffsetBox box_, limit_;
  std::vector<float> lowest_;
  std::vector<std::uint8_t> part_;
  std::vector<float> centre_;  // the lowest point on each offset's centre line (empty: not kept)
  std::vector<std::uint8_t> centre_part_;
  std::vector<std::string> part_names_;
  double tip_radius_mm_ = 0.0, tip_height_mm_ = 0.0;
};

// The thesis's cone: around the tip, the head rises at 'angle_deg' from the horizontal up to
// 'height_mm' (beyond the radius where it reaches that height nothing of the head is modelled).
void add_cone(HeadUnderside& head, double angle_deg, double height_mm);
// The offsets add_cone fills: the square around the tip out to where the cone reaches 'height_mm'.
OffsetBox cone_box(double cell_mm, double angle_deg, double height_mm);

}  // namespace nps
