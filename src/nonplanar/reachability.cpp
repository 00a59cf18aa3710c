// The reachability check: a walk through the print in its real order on a height grid of the
// printed material, testing the head at every grid point of every shell; repeated until what it
// cuts (which then prints planar) cuts nothing more.
#include "nonplanar_slicer/nonplanar/reachability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/nonplanar/cell_grid.hpp"
#include "nonplanar_slicer/nonplanar/head_clearance.hpp"
#include "surface_cells.hpp"

namespace nps {
namespace {

struct ShellEvent {
  int layer;
  int surface;  // index into the SurfaceCells
  int shell;
};

// The walk of one pass; 'changed' tells whether it cut any top shell.
class ReachabilityWalk {
 public:
  ReachabilityWalk(const CellGrid& grid, const std::vector<Layer>& layers, const std::vector<ExPolygons>& slices,
                   std::vector<SurfaceCells>& surfaces, const HeadBlocks& head, const HeadBlocks& wide_head,
                   const ReachabilityOptions& options)
      : grid_(grid),
        layers_(layers),
        surfaces_(surfaces),
        head_(head),
        wide_head_(wide_head),
        options_(options),
        all_(grid),
        planar_(grid.size(), -HeadUnderside::kNone),
        test_(grid),
        owner_(grid.size(), -1),
        owner_cell_(grid.size(), -1),
        reach_(wide_head.head()),
        cut_in_pass_(grid.size(), 0),
        changed_(grid.size(), 0) {
    double highest_surface = -HeadUnderside::kNone;
    for (std::size_t s = 0; s < surfaces.size(); ++s) {
      const SurfaceCells& sc = surfaces[s];
      for (std::size_t k = 0; k < sc.cells.size(); ++k) {
        const auto q = static_cast<std::size_t>(sc.cells[k]);
        if (owner_[q] >= 0) continue;  // under two surfaces: the first makes room there
        owner_[q] = static_cast<int>(s);
        owner_cell_[q] = static_cast<int>(k);
      }
      for (int shell = 0; shell < options.shells; ++shell)
        events_.push_back({std::max(0, sc.home - shell), static_cast<int>(s), shell});
      highest_surface = std::max(highest_surface, sc.surface->z_max_mm);
    }
    // Per row, the owned cells' columns, in order.
    std::vector<std::vector<int>> owned_columns(static_cast<std::size_t>(grid.rows));
    for (int y = 0; y < grid.rows; ++y)
      for (int x = 0; x < grid.columns; ++x)
        if (owner_[grid.index(x, y)] >= 0) owned_columns[static_cast<std::size_t>(y)].push_back(x);
    // Each layer's cells split once into runs printed planar in every pass (a plain max) and
    // the cells where a surface's stack may take the layer's place, which the walk decides;
    // layers above every shell and every buried test are never walked.
    const double thickness = options.shells * options.shell_height_mm;
    const double last_z = highest_surface + 1.5 * options.shell_height_mm;
    free_runs_.resize(layers.size());
    owned_cells_.resize(layers.size());
    owned_free_.resize(layers.size());
    std::size_t walked = 0;
    while (walked < layers.size() && layers[walked].slice_z_mm <= last_z + 1e-9) ++walked;
    // Layers rasterised side by side; the buried cells joined in layer order after.
    std::vector<std::vector<int>> buried(walked);
    tbb::parallel_for(std::size_t(0), walked, [&](std::size_t j) {
      for (const CellRun& run : rasterize(grid, slices[j])) {
        const std::vector<int>& owned = owned_columns[static_cast<std::size_t>(run.y)];
        int start = run.x0;
        for (auto it = std::lower_bound(owned.begin(), owned.end(), run.x0); it != owned.end() && *it <= run.x1; ++it) {
          const std::size_t q = grid.index(*it, run.y);
          const double above = layers[j].slice_z_mm - cell_height(q);
          if (above > 1e-6 && above <= 1.5 * options.shell_height_mm) buried[j].push_back(static_cast<int>(q));
          if (!in_stack(q, layers[j].slice_z_mm, thickness)) {
            owned_free_[j].push_back(static_cast<int>(q));
            continue;
          }
          if (*it > start) free_runs_[j].push_back({run.y, start, *it - 1});
          owned_cells_[j].push_back(static_cast<int>(grid.index(*it, run.y)));
          start = *it + 1;
        }
        if (start <= run.x1) free_runs_[j].push_back({run.y, start, run.x1});
      }
    });
    for (const std::vector<int>& cells : buried) buried_.insert(buried_.end(), cells.begin(), cells.end());
    mark_buried();
    // The highest material can stand while layer j prints: its top, or a shell printed by then.
    ceiling_.resize(layers.size());
    for (std::size_t j = 0; j < layers.size(); ++j) {
      ceiling_[j] = static_cast<float>(layers[j].top_z_mm);
      for (const SurfaceCells& sc : surfaces)
        if (sc.home - options.shells + 1 <= static_cast<int>(j))
          ceiling_[j] = std::max(ceiling_[j], static_cast<float>(sc.surface->z_max_mm));
    }
    // The print order of plan_once: by layer, the deeper shells of a layer first.
    std::stable_sort(events_.begin(), events_.end(), [](const ShellEvent& a, const ShellEvent& b) {
      return a.layer != b.layer ? a.layer < b.layer : a.shell > b.shell;
    });
  }

  // Where the part goes on right above a surface (a post standing on it, another shell of the
  // mesh over it), the surface is inside the part, not its top: it prints planar.
  void mark_buried() {
    for (const int cell : buried_) {
      const auto q = static_cast<std::size_t>(cell);
      SurfaceCells& sc = surfaces_[static_cast<std::size_t>(owner_[q])];
      const auto k = static_cast<std::size_t>(owner_cell_[q]);
      if (sc.tested[k] && sc.kept[k]) cut_with_neighbours(owner_[q], k, "the part itself, standing on it");
    }
  }

  // The surface's height over owned cell 'q'.
  double cell_height(std::size_t q) const {
    return surfaces_[static_cast<std::size_t>(owner_[q])].height[static_cast<std::size_t>(owner_cell_[q])];
  }

  // True when a layer sliced at 'slice_z' lies in the stack under owned cell 'q', where the
  // stack takes its place if the surface is kept there.
  bool in_stack(std::size_t q, double slice_z, double thickness) const {
    const double surface_z = cell_height(q);
    return slice_z + thickness >= surface_z && slice_z <= surface_z + 1e-9;
  }

  bool run() {
    // After the first pass a point's answer can only change where material near it did: where
    // a stack was cut since the pass before (see check_shell).
    if (passes_++ > 0) {
      changed_ = cut_in_pass_;
      counts_valid_ = false;
    }
    std::fill(cut_in_pass_.begin(), cut_in_pass_.end(), 0);
    all_.clear();
    std::fill(planar_.begin(), planar_.end(), -HeadUnderside::kNone);
    bool changed = false;
    std::size_t next = 0;
    for (std::size_t j = 0; j < layers_.size() && next < events_.size(); ++j) {
      add_planar_layer(j);
      while (next < events_.size() && events_[next].layer == static_cast<int>(j)) changed |= check_shell(events_[next++]);
    }
    // Cuts never give area back: a surface cut below the minimum area now prints planar, and
    // the next pass meets it as planar layers.
    if (changed)
      for (SurfaceCells& sc : surfaces_) changed |= give_up_if_too_small(sc);
    return changed;
  }

 private:
  // The planar paths of layer 'j': its slice, except where a kept stack has taken its place.
  void add_planar_layer(std::size_t j) {
    const auto top = static_cast<float>(layers_[j].top_z_mm);
    for (const CellRun& run : free_runs_[j]) {
      float* all = &all_.heights()[grid_.index(run.x0, run.y)];
      for (int i = 0; i <= run.x1 - run.x0; ++i) all[i] = std::max(all[i], top);
      all_.note_raised(run.y, run.x0, run.x1, top);
    }
    for (int cell : owned_free_[j]) planar_[static_cast<std::size_t>(cell)] = std::max(planar_[static_cast<std::size_t>(cell)], top);
    for (int cell : owned_cells_[j]) {
      const auto q = static_cast<std::size_t>(cell);
      // Only cells in a stack are listed here (the others print planar in every pass).
      if (surfaces_[static_cast<std::size_t>(owner_[q])].kept[static_cast<std::size_t>(owner_cell_[q])]) continue;
      all_.raise(q, top);
      planar_[q] = std::max(planar_[q], top);
    }
  }

  // Tests shell 'e' against what is printed before it, then adds it. True when its top shell
  // lost cells.
  bool check_shell(const ShellEvent& e) {
    SurfaceCells& sc = surfaces_[static_cast<std::size_t>(e.surface)];
    const float depth = static_cast<float>(e.shell * options_.shell_height_mm);
    changed_top_ = false;
    std::vector<int> points, local;
    std::vector<float> tips;
    const bool again = passes_ > 1;
    if (again && !counts_valid_) {
      changed_counts_ = MarkedCellCounts(grid_, changed_);
      counts_valid_ = true;
      changed_since_counts_.clear();
    }
    const float ceiling = ceiling_[static_cast<std::size_t>(e.layer)];
    for (std::size_t k = 0; k < sc.cells.size(); ++k) {
      if (!sc.tested[k] || !sc.kept[k] || (e.shell > 0 && sc.lower_blocked[static_cast<std::size_t>(e.shell)][k]))
        continue;
      const float tip = sc.height[k] - depth - sc.tip_allowance;
      // The head comes no lower than the highest material can stand farther out than 'near'.
      const int near = reach_.cells_within(ceiling - tip);
      if (near < 0) continue;
      // It passed in the pass before, and nothing near it has changed since: it passes again
      // (material and the head's cells are both known to a cell, hence one more).
      if (again && !changed_near(sc.cells[k] % grid_.columns, sc.cells[k] / grid_.columns, near + 1)) continue;
      points.push_back(sc.cells[k]);
      local.push_back(static_cast<int>(k));
      tips.push_back(tip);
    }
    if (!points.empty()) test_points(e, sc, depth, points, local, tips);
    // The shell is printed now (where its surface is kept: a hole of a lower shell still
    // counts, which errs on the side of more material).
    for (std::size_t k = 0; k < sc.cells.size(); ++k)
      if (sc.kept[k]) all_.raise(static_cast<std::size_t>(sc.cells[k]), sc.height[k] - depth);
    return changed_top_;
  }

  // The head at 'points' (cells 'local' of 'sc', tips at 'tips') against what is printed
  // before shell 'e'; cuts or blocks where it meets material.
  void test_points(const ShellEvent& e, SurfaceCells& sc, float depth, const std::vector<int>& points,
                   const std::vector<int>& local, std::vector<float>& tips) {
    // Everything printed before, but the surface's own stack: its shells are judged below, as
    // one surface against itself (the shell printed now stands highest of them everywhere).
    // The stack's cells are lowered in place for the test and put back after (a copy of the
    // whole grid per shell cost more than the test).
    std::vector<float>& heights = all_.heights();
    saved_.clear();
    for (std::size_t k = 0; k < sc.cells.size(); ++k) {
      const auto q = static_cast<std::size_t>(sc.cells[k]);
      saved_.push_back(heights[q]);
      if (sc.kept[k] && owner_[q] == e.surface) heights[q] = planar_[q];
    }
    const MaterialHeights::Blocks before = all_.refresh_blocks_over(sc.cells);
    std::vector<int> hits(points.size(), -1);
    find_head_hits(all_, wide_head_, points, tips, hits);
    for (std::size_t k = 0; k < sc.cells.size(); ++k) heights[static_cast<std::size_t>(sc.cells[k])] = saved_[k];
    all_.restore(before);
    if (e.shell == 0) {
      // The surface against itself: every shell lies at the same depth under it.
      test_.clear();
      for (std::size_t k = 0; k < sc.cells.size(); ++k)
        if (sc.kept[k]) test_.raise(static_cast<std::size_t>(sc.cells[k]), sc.height[k]);
      for (std::size_t i = 0; i < tips.size(); ++i) tips[i] += depth;
      // Both are the same smooth surface, known at the cell centres: no widening; it rises by
      // at most its height range and its steepest slope (from cell centre to cell centre, the
      // tip standing up to the allowance lower).
      const float rise = static_cast<float>(sc.surface->z_max_mm - sc.surface->z_min_mm) + sc.tip_allowance;
      const float slope = static_cast<float>(std::tan(sc.surface->max_slope_deg * M_PI / 180.0));
      find_head_hits(test_, head_, points, tips, hits, rise, slope, sc.tip_allowance);
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (hits[i] < 0) continue;
      const auto k = static_cast<std::size_t>(local[i]);
      if (e.shell > 0) {
        sc.lower_blocked[static_cast<std::size_t>(e.shell)][k] = 1;
        continue;
      }
      changed_top_ = true;
      if (sc.first_cut_layer < 0 || e.layer < sc.first_cut_layer) sc.first_cut_layer = e.layer;
      cut_with_neighbours(e.surface, k, head_.head().part_names()[static_cast<std::size_t>(hits[i])]);
    }
  }

  // A surface cut below the minimum area prints planar: all of it goes planar at once, so the
  // shells checked after it meet it as the planar layers it becomes (not as a stack it will
  // never be), and it is not tested again. True when it was given up now.
  bool give_up_if_too_small(SurfaceCells& sc) {
    if (sc.given_up || std::all_of(sc.kept.begin(), sc.kept.end(), [](char k) { return k != 0; })) return false;
    // An upper bound of the kept projection's area, without polygons: the kept cells, and the
    // projection's border strip that no cell covers.
    std::size_t kept_cells = 0;
    for (const char k : sc.kept) kept_cells += k ? 1 : 0;
    const double bound = static_cast<double>(kept_cells) * grid_.cell_mm * grid_.cell_mm + sc.uncovered_bound_mm2;
    if (bound >= options_.min_area_mm2) return false;
    sc.given_up = true;
    sc.kept_when_given_up = sc.kept;
    for (std::size_t k = 0; k < sc.cells.size(); ++k) {
      if (!sc.kept[k]) continue;
      sc.kept[k] = 0;
      mark_cut(static_cast<std::size_t>(sc.cells[k]));
    }
    return true;
  }

  // Cuts cell 'k' of 'sc' and its neighbours: the tip of a path near the cut may stand anywhere
  // in a kept cell next to it, and the projection's border beyond the tested cells' centres
  // (never tested itself) must not be left as a sliver that still prints nonplanar. The area
  // it takes out of the projection (its cells whose centre lies in it) goes to 'why'.
  void cut_with_neighbours(int surface, std::size_t k, const std::string& why) {
    SurfaceCells& sc = surfaces_[static_cast<std::size_t>(surface)];
    const int q = sc.cells[k];
    const int x = q % grid_.columns, y = q / grid_.columns;
    double& area = sc.cut_by_part[why];
    const double cell_area = grid_.cell_mm * grid_.cell_mm;
    const auto cut = [&](std::size_t cell, std::size_t index) {
      if (!sc.kept[index]) return;
      sc.kept[index] = 0;
      mark_cut(cell);
      if (sc.tested[index]) area += cell_area;
    };
    cut(static_cast<std::size_t>(q), k);
    for (int ny = std::max(0, y - 1); ny <= std::min(grid_.rows - 1, y + 1); ++ny)
      for (int nx = std::max(0, x - 1); nx <= std::min(grid_.columns - 1, x + 1); ++nx) {
        const std::size_t n = grid_.index(nx, ny);
        if (owner_[n] == surface) cut(n, static_cast<std::size_t>(owner_cell_[n]));
      }
  }

  // Material changes at cell 'q' (its stack prints planar now): for this pass and the next.
  void mark_cut(std::size_t q) {
    cut_in_pass_[q] = 1;
    if (!changed_[q]) {
      changed_[q] = 1;
      // A few cells are looked at one by one; more, and the counts are made again.
      if (changed_since_counts_.size() < kCellsBeforeRecount)
        changed_since_counts_.push_back(static_cast<int>(q));
      else
        counts_valid_ = false;
    }
  }

  // True when a cell within 'r' cells (Chebyshev) of (x, y) changed since the pass before.
  bool changed_near(int x, int y, int r) const {
    if (changed_counts_.around(x, y, r) > 0) return true;
    for (const int q : changed_since_counts_)
      if (std::abs(q % grid_.columns - x) <= r && std::abs(q / grid_.columns - y) <= r) return true;
    return false;
  }

  const CellGrid& grid_;
  const std::vector<Layer>& layers_;
  std::vector<SurfaceCells>& surfaces_;
  const HeadBlocks& head_;       // for the surface against itself, sampled at cell centres
  const HeadBlocks& wide_head_;  // for the surface against other material, known to a cell
  const ReachabilityOptions& options_;
  std::vector<std::vector<CellRun>> free_runs_;  // per layer: its runs of cells planar in every pass
  std::vector<std::vector<int>> owned_cells_;    // per layer: its cells in some surface's stack
  std::vector<std::vector<int>> owned_free_;     // per layer: owned cells of its free runs
  std::vector<int> buried_;  // owned cells with a layer slice just above the surface, in layer order
  MaterialHeights all_;     // everything printed so far
  std::vector<float> planar_;  // the planar layers alone, over the owned cells (the only ones read)
  MaterialHeights test_;    // a surface's own shells, as one shell tests against them
  std::vector<float> saved_;  // all_ over a surface's cells while its own stack is lowered for a test
  std::vector<int> owner_;       // the surface (index) whose stack takes a cell, -1: none
  std::vector<int> owner_cell_;  // and the cell's index within that surface
  std::vector<ShellEvent> events_;
  const HeadReach reach_;          // of the wider head, which is nowhere higher
  std::vector<float> ceiling_;     // per layer: the highest material may stand while it prints
  int passes_ = 0;
  std::vector<char> cut_in_pass_;  // cells cut in this pass
  std::vector<char> changed_;      // cells cut in this pass or the one before
  MarkedCellCounts changed_counts_{CellGrid{}, {}};
  bool counts_valid_ = false;
  // Cells changed since changed_counts_ was made, while they are few.
  static constexpr std::size_t kCellsBeforeRecount = 64;
  std::vector<int> changed_since_counts_;
  bool changed_top_ = false;       // the shell being checked lost top-shell cells
};

}  // namespace

ReachabilityResult check_reachability(const TriangleMesh& mesh, const std::vector<Layer>& layers,
                                      const std::vector<ExPolygons>& slices,
                                      std::vector<NonplanarSurface>& surfaces, const HeadUnderside& head,
                                      const ReachabilityOptions& options,
                                      const std::function<void()>& alongside) {
  ReachabilityResult result;
  const CellGrid grid = grid_over(mesh, head.cell_mm());
  std::vector<NonplanarSurface*> walked;
  for (NonplanarSurface& s : surfaces)
    if (s.verdict != SurfaceVerdict::Rejected && !s.projection.empty()) walked.push_back(&s);
  // The surfaces are put on the grid side by side, and judged side by side after the walk.
  std::vector<SurfaceCells> cells(walked.size());
  tbb::parallel_for(std::size_t(0), walked.size(), [&](std::size_t n) {
    cells[n] = surface_cells(mesh, grid, *walked[n], layers, options.shells);
  });
  if (cells.empty()) {
    if (alongside) alongside();
    return result;
  }
  // The surface against itself: head and surface both at cell centres.
  // The two heads are independent: prepared side by side.
  std::unique_ptr<const HeadUnderside> centred, wide;
  std::unique_ptr<const HeadBlocks> blocks, wide_blocks;
  tbb::parallel_invoke(
      [&] {
        centred = std::make_unique<const HeadUnderside>(head.at_centres());
        blocks = std::make_unique<const HeadBlocks>(*centred);
      },
      [&] {
        wide = std::make_unique<const HeadUnderside>(head.widened_by_one_cell());
        wide_blocks = std::make_unique<const HeadBlocks>(*wide);
      });
  ReachabilityWalk walk(grid, layers, slices, cells, *blocks, *wide_blocks, options);
  tbb::task_group side;
  if (alongside) side.run(alongside);
  // Each pass only ever cuts, so the walk ends; it ends when a pass cuts nothing. Isolated:
  // waiting inside a pass, this thread does the walk's own work, not the side's.
  tbb::this_task_arena::isolate([&] {
    do {
      ++result.passes;
    } while (walk.run());
  });
  std::vector<std::vector<ShellHole>> holes(cells.size());
  tbb::parallel_for(std::size_t(0), cells.size(), [&](std::size_t n) {
    SurfaceCells& sc = cells[n];
    record_verdict(grid, sc, options.min_area_mm2);
    if (sc.surface->verdict == SurfaceVerdict::Rejected) return;
    for (int shell = 1; shell < options.shells; ++shell) {
      std::vector<char> blocked(grid.size(), 0);
      bool any = false;
      for (std::size_t k = 0; k < sc.cells.size(); ++k) {
        if (!sc.kept[k] || !sc.lower_blocked[static_cast<std::size_t>(shell)][k]) continue;
        blocked[static_cast<std::size_t>(sc.cells[k])] = 1;
        any = true;
      }
      if (any) {
        // Grown by a cell, as the cut of the top shell is.
        holes[n].push_back({sc.surface->id, shell, offset_ex(cells_to_polygons(grid, blocked), scaled(grid.cell_mm))});
      }
    }
  });
  for (std::vector<ShellHole>& surface_holes : holes)
    for (ShellHole& hole : surface_holes) result.shell_holes.push_back(std::move(hole));
  side.wait();
  return result;
}

}  // namespace nps
