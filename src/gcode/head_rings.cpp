// The printhead's rings around the nozzle, from its underside.
#include "head_rings.hpp"

#include <algorithm>
#include <cmath>

namespace nps {

std::vector<HeadRing> head_rings(const HeadUnderside* head) {
  std::vector<HeadRing> rings;
  if (!head) return rings;
  const double cell = head->cell_mm();
  const double reach = head->reach_cells() * cell;
  // Ring k spans inner_k = 2^(k-1) mm (0 for the first) to outer_k = 2^k mm, one cell wider on
  // both sides: in cells, squared, inner - 1 <= |d| <= outer + 1.
  std::vector<double> outer_mm, near, far;
  for (double inner = 0.0, outer = 1.0; inner < reach + cell; inner = outer, outer *= 2.0) {
    outer_mm.push_back(outer);
    near.push_back(std::max(0.0, inner / cell - 1.0));
    far.push_back(outer / cell + 1.0);
  }
  // One look at every offset, for every ring it falls in.
  std::vector<float> lowest(near.size(), HeadUnderside::kNone);
  const OffsetBox& box = head->box();
  for (int dy = box.y0; dy <= box.y1; ++dy)
    for (int dx = box.x0; dx <= box.x1; ++dx) {
      const float z = head->lowest(dx, dy);
      if (z == HeadUnderside::kNone) continue;
      const double d2 = static_cast<double>(dx) * dx + static_cast<double>(dy) * dy;
      for (std::size_t k = 0; k < near.size(); ++k)
        if (d2 >= near[k] * near[k] && d2 <= far[k] * far[k]) lowest[k] = std::min(lowest[k], z);
    }
  for (std::size_t k = 0; k < near.size(); ++k) {
    if (lowest[k] != HeadUnderside::kNone) rings.push_back({outer_mm[k] + cell, lowest[k]});
  }
  return rings;
}

}  // namespace nps
