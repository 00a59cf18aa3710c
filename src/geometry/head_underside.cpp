// The printhead's underside as an offset grid: the cone, the tip zone, the one-cell widening.
#include "nonplanar_slicer/geometry/head_underside.hpp"

#include <algorithm>
#include <cmath>

namespace nps {

HeadUnderside::HeadUnderside(double cell_mm, int radius_cells)
    : cell_mm_(cell_mm),
      radius_(std::max(0, radius_cells)),
      lowest_(static_cast<std::size_t>(2 * radius_ + 1) * static_cast<std::size_t>(2 * radius_ + 1), kNone),
      part_(lowest_.size(), 0),
      centre_(lowest_.size(), kNone),
      centre_part_(lowest_.size(), 0) {}

void HeadUnderside::add_part(const std::string& name, int x0, int y0, int columns, int rows,
                             const std::vector<double>& lowest_mm, const std::vector<double>& at_centre_mm) {
  const std::vector<double>& centre_mm = at_centre_mm.empty() ? lowest_mm : at_centre_mm;
  auto found = std::find(part_names_.begin(), part_names_.end(), name);
  if (found == part_names_.end()) found = part_names_.insert(part_names_.end(), name);
  const auto id = static_cast<std::uint8_t>(found - part_names_.begin());
  const int n = side();
  for (int r = 0; r < rows; ++r) {
    const int y = y0 + r;
    if (y < 0 || y >= n) continue;
    for (int c = 0; c < columns; ++c) {
      const int x = x0 + c;
      if (x < 0 || x >= n) continue;
      const float z = static_cast<float>(lowest_mm[static_cast<std::size_t>(r) * columns + c]);
      const std::size_t i = static_cast<std::size_t>(y) * n + x;
      if (z < lowest_[i]) {
        lowest_[i] = z;
        part_[i] = id;
      }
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
      if (std::max(std::abs(dx), std::abs(dy)) > radius_) continue;
      if (std::hypot(dx, dy) * cell_mm_ > radius_mm) continue;
      for (float* z : {&lowest_[index(dx, dy)], &centre_[index(dx, dy)]})
        if (*z != kNone) *z = std::max(*z, static_cast<float>(height_mm));
    }
}

HeadUnderside HeadUnderside::at_centres() const {
  HeadUnderside centred = *this;
  centred.lowest_ = centre_;
  centred.part_ = centre_part_;
  return centred;
}

HeadUnderside HeadUnderside::widened_by_one_cell() const {
  HeadUnderside wide = *this;
  const int n = side();
  // The parts that come down to the tip zone's height.
  std::vector<char> smooth(part_names_.size(), 0);
  for (std::size_t i = 0; i < lowest_.size(); ++i)
    if (lowest_[i] <= tip_height_mm_ + 1e-6) smooth[part_[i]] = 1;
  // Each offset takes the lowest of itself and of its 8 neighbours that are not smooth; in two
  // passes of three: along rows ('own' with the offset itself, 'rough' without smooth parts),
  // then down the columns (the offset's own row, the rough rows above and below).
  std::vector<float> own(lowest_.size()), rough(lowest_.size(), kNone);
  std::vector<std::uint8_t> own_part(lowest_.size()), rough_part(lowest_.size(), 0);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * n + x;
      own[i] = lowest_[i];
      own_part[i] = part_[i];
      for (int nx = std::max(0, x - 1); nx <= std::min(n - 1, x + 1); ++nx) {
        const std::size_t j = static_cast<std::size_t>(y) * n + nx;
        if (smooth[part_[j]] || !(lowest_[j] < rough[i])) continue;
        rough[i] = lowest_[j];
        rough_part[i] = part_[j];
        if (nx != x && rough[i] < own[i]) {
          own[i] = rough[i];
          own_part[i] = rough_part[i];
        }
      }
    }
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * n + x;
      float low = own[i];
      std::uint8_t part = own_part[i];
      for (int ny : {y - 1, y + 1}) {
        if (ny < 0 || ny >= n) continue;
        const std::size_t j = static_cast<std::size_t>(ny) * n + x;
        if (rough[j] < low) {
          low = rough[j];
          part = rough_part[j];
        }
      }
      wide.lowest_[i] = low;
      wide.part_[i] = part;
    }
  if (tip_height_mm_ > 0.0) wide.set_tip_zone(tip_radius_mm_, tip_height_mm_);
  return wide;
}

int HeadUnderside::reach_cells() const {
  int reach = 0;
  for (int dy = -radius_; dy <= radius_; ++dy)
    for (int dx = -radius_; dx <= radius_; ++dx)
      if (lowest_[index(dx, dy)] != kNone) reach = std::max({reach, std::abs(dx), std::abs(dy)});
  return reach;
}

void add_cone(HeadUnderside& head, double angle_deg, double height_mm) {
  const double slope = std::tan(angle_deg * M_PI / 180.0);
  const double cell = head.cell_mm(), half_cell = 0.5 * cell;
  // Beyond the radius where the cone reaches its height there is no cone.
  const int r = std::min(head.radius_cells(), static_cast<int>(std::ceil(height_mm / slope / cell)) + 1);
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
  const int first = head.radius_cells() - r;
  head.add_part("cone", first, first, 2 * r + 1, 2 * r + 1, lowest, at_centre);
}

}  // namespace nps
