// The printhead's underside as an offset grid: the cone, the tip zone, the one-cell widening.
#include "nonplanar_slicer/geometry/head_underside.hpp"

#include <algorithm>
#include <cmath>

namespace nps {

int OffsetBox::extent() const {
  if (empty()) return -1;
  return std::max({std::abs(x0), std::abs(x1), std::abs(y0), std::abs(y1)});
}

OffsetBox OffsetBox::united(const OffsetBox& other) const {
  if (empty()) return other;
  if (other.empty()) return *this;
  return {std::min(x0, other.x0), std::max(x1, other.x1), std::min(y0, other.y0), std::max(y1, other.y1)};
}

OffsetBox OffsetBox::intersected(const OffsetBox& other) const {
  return {std::max(x0, other.x0), std::min(x1, other.x1), std::max(y0, other.y0), std::min(y1, other.y1)};
}

HeadUnderside::HeadUnderside(double cell_mm, const OffsetBox& box, const OffsetBox& limit)
    : HeadUnderside(cell_mm, box, limit, true) {}

HeadUnderside::HeadUnderside(double cell_mm, const OffsetBox& box, const OffsetBox& limit, bool with_centres)
    : cell_mm_(cell_mm),
      box_(box.intersected(limit)),
      limit_(limit),
      lowest_(static_cast<std::size_t>(box_.columns()) * static_cast<std::size_t>(box_.rows()), kNone),
      part_(lowest_.size(), 0) {
  if (box_.empty()) box_ = OffsetBox{};
  if (with_centres) {
    centre_.assign(lowest_.size(), kNone);
    centre_part_.assign(lowest_.size(), 0);
  }
}

void HeadUnderside::add_part(const std::string& name, int dx0, int dy0, int columns, int rows,
                             const std::vector<double>& lowest_mm, const std::vector<double>& at_centre_mm) {
  const std::vector<double>& centre_mm = at_centre_mm.empty() ? lowest_mm : at_centre_mm;
  auto found = std::find(part_names_.begin(), part_names_.end(), name);
  if (found == part_names_.end()) found = part_names_.insert(part_names_.end(), name);
  const auto id = static_cast<std::uint8_t>(found - part_names_.begin());
  for (int r = 0; r < rows; ++r) {
    const int dy = dy0 + r;
    if (dy < box_.y0 || dy > box_.y1) continue;
    for (int c = 0; c < columns; ++c) {
      const int dx = dx0 + c;
      if (dx < box_.x0 || dx > box_.x1) continue;
      const float z = static_cast<float>(lowest_mm[static_cast<std::size_t>(r) * columns + c]);
      const std::size_t i = index(dx, dy);
      if (z < lowest_[i]) {
        lowest_[i] = z;
        part_[i] = id;
      }
      if (centre_.empty()) continue;
      const float zc = static_cast<float>(centre_mm[static_cast<std::size_t>(r) * columns + c]);
      if (zc < centre_[i]) {
        centre_[i] = zc;
        centre_part_[i] = id;
      }
    }
  }
}

void HeadUnderside::set_tip_zone(double radius_mm, double height_mm) {
  tip_radius_mm_ = radius_mm;
  tip_height_mm_ = height_mm;
  const int r = static_cast<int>(std::ceil(radius_mm / cell_mm_));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      if (!box_.contains(dx, dy)) continue;
      if (std::hypot(dx, dy) * cell_mm_ > radius_mm) continue;
      const std::size_t i = index(dx, dy);
      if (lowest_[i] != kNone) lowest_[i] = std::max(lowest_[i], static_cast<float>(height_mm));
      if (!centre_.empty() && centre_[i] != kNone) centre_[i] = std::max(centre_[i], static_cast<float>(height_mm));
    }
}

HeadUnderside HeadUnderside::at_centres() const {
  if (centre_.empty()) return *this;
  HeadUnderside centred(cell_mm_, box_, limit_, false);
  centred.lowest_ = centre_;
  centred.part_ = centre_part_;
  centred.part_names_ = part_names_;
  centred.tip_radius_mm_ = tip_radius_mm_;
  centred.tip_height_mm_ = tip_height_mm_;
  return centred;
}

HeadUnderside HeadUnderside::widened_by_one_cell() const {
  const OffsetBox grown{box_.x0 - 1, box_.x1 + 1, box_.y0 - 1, box_.y1 + 1};
  HeadUnderside wide(cell_mm_, grown, limit_, false);
  wide.part_names_ = part_names_;
  wide.tip_radius_mm_ = tip_radius_mm_;
  wide.tip_height_mm_ = tip_height_mm_;
  const OffsetBox& out = wide.box_;
  // The parts that come down to the tip zone's height.
  std::vector<char> smooth(part_names_.size(), 0);
  for (std::size_t i = 0; i < lowest_.size(); ++i)
    if (lowest_[i] <= tip_height_mm_ + 1e-6) smooth[part_[i]] = 1;
  // Each offset takes the lowest of itself and of its 8 neighbours that are not smooth; in two
  // passes of three: along rows ('rough': the lowest of the three not smooth), then down the
  // columns (the offset itself or its row's rough, the rough rows above and below). The rough
  // rows are kept three at a time: fresh memory is what the widening costs most.
  const auto columns = static_cast<std::size_t>(out.columns());
  std::vector<float> rough(3 * columns);
  std::vector<std::uint8_t> rough_part(3 * columns);
  const auto slot = [&](int dy) { return static_cast<std::size_t>(dy - out.y0) % 3 * columns; };
  const auto fill_rough = [&](int dy) {
    float* row = &rough[slot(dy)];
    std::uint8_t* row_part = &rough_part[slot(dy)];
    std::fill(row, row + columns, kNone);
    if (dy < box_.y0 || dy > box_.y1) return;
    for (int dx = out.x0; dx <= out.x1; ++dx) {
      const auto i = static_cast<std::size_t>(dx - out.x0);
      for (int nx = std::max(box_.x0, dx - 1); nx <= std::min(box_.x1, dx + 1); ++nx) {
        const std::size_t j = index(nx, dy);
        if (smooth[part_[j]] || !(lowest_[j] < row[i])) continue;
        row[i] = lowest_[j];
        row_part[i] = part_[j];
      }
    }
  };
  fill_rough(out.y0);
  for (int dy = out.y0; dy <= out.y1; ++dy) {
    if (dy + 1 <= out.y1) fill_rough(dy + 1);
    for (int dx = out.x0; dx <= out.x1; ++dx) {
      const auto c = static_cast<std::size_t>(dx - out.x0);
      float low = lowest(dx, dy);
      std::uint8_t part = box_.contains(dx, dy) ? part_[index(dx, dy)] : 0;
      for (int ny : {dy, dy - 1, dy + 1}) {
        if (ny < out.y0 || ny > out.y1) continue;
        const std::size_t j = slot(ny) + c;
        if (rough[j] < low) {
          low = rough[j];
          part = rough_part[j];
        }
      }
      const std::size_t i = static_cast<std::size_t>(dy - out.y0) * columns + c;
      wide.lowest_[i] = low;
      wide.part_[i] = part;
    }
  }
  if (tip_height_mm_ > 0.0) wide.set_tip_zone(tip_radius_mm_, tip_height_mm_);
  return wide;
}

int HeadUnderside::reach_cells() const {
  int reach = 0;
  for (int dy = box_.y0; dy <= box_.y1; ++dy)
    for (int dx = box_.x0; dx <= box_.x1; ++dx)
      if (lowest_[index(dx, dy)] != kNone) reach = std::max({reach, std::abs(dx), std::abs(dy)});
  return reach;
}

OffsetBox cone_box(double cell_mm, double angle_deg, double height_mm) {
  const double slope = std::tan(angle_deg * M_PI / 180.0);
  // Beyond the radius where the cone reaches its height there is no cone.
  return OffsetBox::square(static_cast<int>(std::ceil(height_mm / slope / cell_mm)) + 1);
}

void add_cone(HeadUnderside& head, double angle_deg, double height_mm) {
  const double slope = std::tan(angle_deg * M_PI / 180.0);
  const double cell = head.cell_mm(), half_cell = 0.5 * cell;
  const int r = cone_box(cell, angle_deg, height_mm).x1;
  std::vector<double> lowest, at_centre;
  lowest.reserve(static_cast<std::size_t>(2 * r + 1) * (2 * r + 1));
  at_centre.reserve(lowest.capacity());
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      // The cone's lowest point over the cell: at the cell's point nearest the tip.
      const double nx = std::max(0.0, std::abs(dx) * cell - half_cell);
      const double ny = std::max(0.0, std::abs(dy) * cell - half_cell);
      const double z = std::hypot(nx, ny) * slope;
      lowest.push_back(z <= height_mm ? z : static_cast<double>(HeadUnderside::kNone));
      const double zc = std::hypot(dx, dy) * cell * slope;
      at_centre.push_back(zc <= height_mm ? zc : static_cast<double>(HeadUnderside::kNone));
    }
  head.add_part("cone", -r, -r, 2 * r + 1, 2 * r + 1, lowest, at_centre);
}

}  // namespace nps
