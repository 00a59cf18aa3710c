// Where the printhead, with its tip at given points, meets material of a height grid: the
// exact question of the reachability check, answered block by block.
#pragma once

#include <utility>
#include <vector>

#include "nonplanar_slicer/geometry/head_underside.hpp"
#include "nonplanar_slicer/nonplanar/cell_grid.hpp"

namespace nps {

// The head's offsets in blocks of kBlock x kBlock cells, each with its lowest underside, so
// whole blocks of material far below the head are passed over at once.
class HeadBlocks {
 public:
  static constexpr int kBlock = 4;
  explicit HeadBlocks(const HeadUnderside& head);

  struct Block {
    int dx0, dy0;       // first offset of the block (multiples of kBlock)
    float lowest;       // of the head over the block
    float farthest_mm;  // distance of the block's farthest offset from the tip
  };
  const std::vector<Block>& blocks() const { return blocks_; }
  const HeadUnderside& head() const { return head_; }
  float lowest() const { return lowest_; }

 private:
  const HeadUnderside& head_;
  std::vector<Block> blocks_;  // only blocks where some part of the head is
  float lowest_ = HeadUnderside::kNone;
};

// How far from the tip the head comes down low: material standing at most 'rise_mm' over the
// tip can meet the head only within cells_within(rise_mm) cells of it (Chebyshev distance).
class HeadReach {
 public:
  explicit HeadReach(const HeadUnderside& head);
  // -1 when the head is nowhere lower than 'rise_mm' above the tip.
  int cells_within(float rise_mm) const;

 private:
  std::vector<float> lowest_beyond_;  // per Chebyshev distance c: the head's lowest at c or farther
};

// Material as the highest top per cell of 'grid' (-infinity: none), with its block maxima.
class MaterialHeights {
 public:
  explicit MaterialHeights(const CellGrid& grid);
  const CellGrid& grid() const { return grid_; }
  std::vector<float>& heights() { return heights_; }
  const std::vector<float>& heights() const { return heights_; }
  // The block maxima as they were before a refresh, to put back with the heights.
  struct Blocks {
    std::vector<std::pair<std::size_t, float>> maxima;  // block, its maximum
    float highest;
  };
  // Recomputes the block maxima after heights() changed at 'cells' (and nowhere else); returns
  // what they were.
  Blocks refresh_blocks_over(const std::vector<int>& cells);
  // Puts back the block maxima 'refresh_blocks_over' returned, once heights() are as they were.
  void restore(const Blocks& blocks);
  // Raises cell 'q' to 'top' (if lower), block maxima included.
  void raise(std::size_t q, float top) {
    if (top <= heights_[q]) return;
    heights_[q] = top;
    const auto columns = static_cast<std::size_t>(grid_.columns);
    float& m = block_max_[(q / columns) / HeadBlocks::kBlock * block_columns_ + (q % columns) / HeadBlocks::kBlock];
    if (top > m) m = top;
    if (top > highest_) highest_ = top;
  }
  // After heights() of cells x0..x1 of row y were raised to at most 'top': the block maxima
  // (which may then stand higher than the cells under them; they only ever prune).
  void note_raised(int y, int x0, int x1, float top);
  // No material anywhere.
  void clear();
  // The highest top over the blocks (bx..bx + 1, by..by + 1) (-infinity off the grid).
  float max_of_2x2(int bx, int by) const;
  float highest() const { return highest_; }

 private:
  CellGrid grid_;
  int block_columns_ = 0, block_rows_ = 0;
  std::vector<float> heights_;
  std::vector<float> block_max_;
  std::vector<char> stale_;  // scratch of refresh_blocks_over, per block
  float highest_ = -HeadUnderside::kNone;
};

// For every cell 'points[i]' of the grid (tip at height 'tip_z[i]'), sets 'hit_part[i]' to the
// part of the head (HeadUnderside::part_names index) that meets 'material' there, unless
// 'hit_part[i]' is already >= 0 (known blocked). Material meets the head at offset d when its
// top is higher than the tip plus the head's underside at d (columns of material count as
// solid from below). When the material is known to rise over the tips by at most 'rise_mm',
// and by at most 'slack_mm' plus 'slope' per mm of distance (a surface against itself), head
// blocks above that are passed over.
void find_head_hits(const MaterialHeights& material, const HeadBlocks& head, const std::vector<int>& points,
                    const std::vector<float>& tip_z, std::vector<int>& hit_part,
                    float rise_mm = HeadUnderside::kNone, float slope = HeadUnderside::kNone, float slack_mm = 0.0f);

}  // namespace nps
