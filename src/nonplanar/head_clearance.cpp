// The printhead's underside against a material height grid, pruned block by block.
#include "nonplanar_slicer/nonplanar/head_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

namespace nps {
namespace {

constexpr float kNoMaterial = -HeadUnderside::kNone;

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// Four lanes at once (GCC's vector extension, any target): a head block's row of offsets.
using Float4 = float __attribute__((vector_size(4 * sizeof(float))));
static_assert(HeadBlocks::kBlock == 4, "a head block's row is one Float4");

// True when some h[i] > z + u[i], i < 4.
bool any_above(const float* h, const float* u, float z) {
  Float4 hv, uv;
  std::memcpy(&hv, h, sizeof hv);
  std::memcpy(&uv, u, sizeof uv);
  const auto above = hv > uv + z;
  return (above[0] | above[1] | above[2] | above[3]) != 0;
}

// The same for i < n.
bool any_above(const float* h, const float* u, float z, int n) {
  bool hit = false;
  for (int i = 0; i < n; ++i) hit |= h[i] > z + u[i];
  return hit;
}

}  // namespace

HeadBlocks::HeadBlocks(const HeadUnderside& head) : head_(head) {
  const OffsetBox& box = head.box();
  for (int dy0 = floor_div(box.y0, kBlock) * kBlock; dy0 <= box.y1; dy0 += kBlock)
    for (int dx0 = floor_div(box.x0, kBlock) * kBlock; dx0 <= box.x1; dx0 += kBlock) {
      float lowest = HeadUnderside::kNone;
      for (int dy = dy0; dy < dy0 + kBlock; ++dy)
        for (int dx = dx0; dx < dx0 + kBlock; ++dx) lowest = std::min(lowest, head.lowest(dx, dy));
      if (lowest == HeadUnderside::kNone) continue;
      const auto farthest = [](int first) { return std::max(std::abs(first), std::abs(first + kBlock - 1)); };
      const float farthest_mm = static_cast<float>(std::hypot(farthest(dx0), farthest(dy0)) * head.cell_mm());
      blocks_.push_back({dx0, dy0, lowest, farthest_mm});
      lowest_ = std::min(lowest_, lowest);
    }
}

HeadReach::HeadReach(const HeadUnderside& head)
    : lowest_beyond_(static_cast<std::size_t>(std::max(0, head.box().extent())) + 1, HeadUnderside::kNone) {
  const OffsetBox& box = head.box();
  for (int dy = box.y0; dy <= box.y1; ++dy)
    for (int dx = box.x0; dx <= box.x1; ++dx) {
      float& low = lowest_beyond_[static_cast<std::size_t>(std::max(std::abs(dx), std::abs(dy)))];
      low = std::min(low, head.lowest(dx, dy));
    }
  for (int c = static_cast<int>(lowest_beyond_.size()) - 2; c >= 0; --c)
    lowest_beyond_[static_cast<std::size_t>(c)] =
        std::min(lowest_beyond_[static_cast<std::size_t>(c)], lowest_beyond_[static_cast<std::size_t>(c) + 1]);
}

int HeadReach::cells_within(float rise_mm) const {
  // lowest_beyond_ does not fall with the distance: the last distance still below 'rise_mm'.
  const auto first_clear = std::upper_bound(lowest_beyond_.begin(), lowest_beyond_.end(), rise_mm,
                                            [](float rise, float low) { return low >= rise; });
  return static_cast<int>(first_clear - lowest_beyond_.begin()) - 1;
}

MaterialHeights::MaterialHeights(const CellGrid& grid)
    : grid_(grid),
      block_columns_((grid.columns + HeadBlocks::kBlock - 1) / HeadBlocks::kBlock),
      block_rows_((grid.rows + HeadBlocks::kBlock - 1) / HeadBlocks::kBlock),
      heights_(grid.size(), kNoMaterial),
      block_max_(static_cast<std::size_t>(block_columns_) * block_rows_, kNoMaterial),
      stale_(block_max_.size(), 0) {}

MaterialHeights::Blocks MaterialHeights::refresh_blocks_over(const std::vector<int>& cells) {
  constexpr int B = HeadBlocks::kBlock;
  Blocks before{{}, highest_};
  // The blocks over 'cells', each once ('stale_' is all zero between calls).
  std::vector<std::size_t> stale;
  for (int q : cells) {
    const std::size_t b = static_cast<std::size_t>((q / grid_.columns) / B) * block_columns_ + (q % grid_.columns) / B;
    if (stale_[b]) continue;
    stale_[b] = 1;
    stale.push_back(b);
  }
  before.maxima.reserve(stale.size());
  for (const std::size_t b : stale) {
    stale_[b] = 0;
    before.maxima.emplace_back(b, block_max_[b]);
    const int bx = static_cast<int>(b) % block_columns_, by = static_cast<int>(b) / block_columns_;
    float m = kNoMaterial;
    for (int y = by * B; y < std::min(grid_.rows, (by + 1) * B); ++y)
      for (int x = bx * B; x < std::min(grid_.columns, (bx + 1) * B); ++x) m = std::max(m, heights_[grid_.index(x, y)]);
    block_max_[b] = m;
  }
  highest_ = kNoMaterial;
  for (float m : block_max_) highest_ = std::max(highest_, m);
  return before;
}

void MaterialHeights::restore(const Blocks& blocks) {
  for (const auto& [b, m] : blocks.maxima) block_max_[b] = m;
  highest_ = blocks.highest;
}

void MaterialHeights::note_raised(int y, int x0, int x1, float top) {
  float* row = &block_max_[static_cast<std::size_t>(y / HeadBlocks::kBlock) * block_columns_];
  for (int b = x0 / HeadBlocks::kBlock; b <= x1 / HeadBlocks::kBlock; ++b) row[b] = std::max(row[b], top);
  highest_ = std::max(highest_, top);
}

void MaterialHeights::clear() {
  std::fill(heights_.begin(), heights_.end(), kNoMaterial);
  std::fill(block_max_.begin(), block_max_.end(), kNoMaterial);
  highest_ = kNoMaterial;
}

float MaterialHeights::max_of_2x2(int bx, int by) const {
  float m = kNoMaterial;
  for (int y = std::max(0, by); y <= std::min(block_rows_ - 1, by + 1); ++y)
    for (int x = std::max(0, bx); x <= std::min(block_columns_ - 1, bx + 1); ++x)
      m = std::max(m, block_max_[static_cast<std::size_t>(y) * block_columns_ + x]);
  return m;
}

void find_head_hits(const MaterialHeights& material, const HeadBlocks& head, const std::vector<int>& points,
                    const std::vector<float>& tip_z, std::vector<int>& hit_part, float rise_mm, float slope,
                    float slack_mm) {
  constexpr int B = HeadBlocks::kBlock;
  const CellGrid& grid = material.grid();
  const std::vector<float>& heights = material.heights();
  // The points by block of the grid.
  std::map<std::pair<int, int>, std::vector<int>> by_block;
  float lowest_tip = HeadUnderside::kNone;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (hit_part[i] >= 0) continue;
    const int x = points[i] % grid.columns, y = points[i] / grid.columns;
    by_block[{x / B, y / B}].push_back(static_cast<int>(i));
    lowest_tip = std::min(lowest_tip, tip_z[i]);
  }
  if (by_block.empty() || material.highest() - head.lowest() <= lowest_tip) return;
  // Head blocks that any material could reach at all.
  std::vector<HeadBlocks::Block> reachable;
  for (const HeadBlocks::Block& b : head.blocks()) {
    if (material.highest() - b.lowest <= lowest_tip) continue;
    if (b.lowest >= rise_mm) continue;
    if (slope != HeadUnderside::kNone && b.lowest >= slope * b.farthest_mm + slack_mm) continue;
    reachable.push_back(b);
  }
  const HeadUnderside& under = head.head();
  for (const auto& [block, members] : by_block) {
    float block_tip = HeadUnderside::kNone;
    for (int i : members) block_tip = std::min(block_tip, tip_z[static_cast<std::size_t>(i)]);
    std::vector<int> open = members;  // points of the block not hit yet
    for (const HeadBlocks::Block& b : reachable) {
      if (open.empty()) break;
      // The material under this head block for any point of the grid block: 15 x 15 cells
      // starting at a block corner, so within 2 x 2 blocks.
      const float top = material.max_of_2x2(block.first + b.dx0 / B, block.second + b.dy0 / B);
      if (top - b.lowest <= block_tip) continue;
      // The head block's offsets that lie on the underside's grid.
      const OffsetBox& box = under.box();
      const int dy_first = std::max(b.dy0, box.y0), dy_last = std::min(b.dy0 + B - 1, box.y1);
      const int dx_first = std::max(b.dx0, box.x0), dx_last = std::min(b.dx0 + B - 1, box.x1);
      for (std::size_t k = 0; k < open.size();) {
        const std::size_t i = static_cast<std::size_t>(open[k]);
        const int px = points[i] % grid.columns, py = points[i] / grid.columns;
        const float z = tip_z[i];
        // The block's material stays under the head for this tip (standing higher than the
        // block's lowest): nothing to compare.
        if (top - b.lowest <= z) {
          ++k;
          continue;
        }
        // ... and whose cells lie on the material grid.
        const int x_first = std::max(dx_first, -px), x_last = std::min(dx_last, grid.columns - 1 - px);
        int part = -1;
        for (int dy = std::max(dy_first, -py); dy <= std::min(dy_last, grid.rows - 1 - py) && part < 0; ++dy) {
          const float* u = under.lowest_row(dy) - box.x0;  // at dx
          const float* h = &heights[grid.index(px, py + dy)];  // at dx
          // No early exit: the whole row is compared at once, hits are rare.
          if (!(x_last - x_first == B - 1 ? any_above(&h[x_first], &u[x_first], z)
                                          : any_above(&h[x_first], &u[x_first], z, x_last - x_first + 1)))
            continue;
          for (int dx = x_first; dx <= x_last; ++dx) {
            if (h[dx] > z + u[dx]) {
              part = under.part(dx, dy);
              break;
            }
          }
        }
        if (part >= 0) {
          hit_part[i] = part;
          open[k] = open.back();
          open.pop_back();
        } else {
          ++k;
        }
      }
    }
  }
}

}  // namespace nps
