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
  for (double inner = 0.0, outer = 1.0; inner < reach + cell; inner = outer, outer *= 2.0) {
    float lowest = HeadUnderside::kNone;
    const int r = std::min(head->box().extent(), static_cast<int>(std::ceil(outer / cell)) + 1);
    // In cells, squared: inner - 1 <= |d| <= outer + 1.
    const double near = std::max(0.0, inner / cell - 1.0), far = outer / cell + 1.0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const double d2 = static_cast<double>(dx) * dx + static_cast<double>(dy) * dy;
        if (d2 >= near * near && d2 <= far * far) lowest = std::min(lowest, head->lowest(dx, dy));
      }
    if (lowest != HeadUnderside::kNone) rings.push_back({outer + cell, lowest});
  }
  return rings;
}

}  // namespace nps
