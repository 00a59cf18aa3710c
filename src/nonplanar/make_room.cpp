// Relocation of the top shells under nonplanar surfaces to nonplanar stacks.
#include "nonplanar_slicer/nonplanar/make_room.hpp"

#include <algorithm>

#include <tbb/parallel_for.h>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/slicing/slice_mesh.hpp"

namespace nps {
namespace {

// Added to a lower shell's distance from planar material beside it.
constexpr double kBorderMarginMm = 0.1;

// A lower shell runs its depth below the planar material beside the stack, which stands up to
// half a layer above the surface: it keeps away from it by that height plus a margin (a 45
// degree nozzle clears a step as high as it is away). The top shell meets it.
double keep_away_mm(int shell, double shell_height_mm) {
  return shell == 0 ? 0.0 : shell * shell_height_mm + 0.5 * shell_height_mm + kBorderMarginMm;
}

}  // namespace

bool stack_may_take(const Layer& layer, const NonplanarSurface& surface, double thickness_mm) {
  const double z = layer.slice_z_mm;
  return z <= surface.z_max_mm && z + thickness_mm >= surface.z_min_mm;
}

RoomPlan make_room(const TriangleMesh& mesh, const std::vector<Layer>& layers,
                   std::vector<ExPolygons>& slices, const std::vector<NonplanarSurface>& surfaces,
                   int shells, double shell_height_mm, double resolution_mm) {
  RoomPlan plan;
  plan.covered.resize(layers.size());
  if (shells <= 0 || layers.empty()) return plan;
  const double thickness = shells * shell_height_mm;
  const coord_t reach = scaled(keep_away_mm(shells - 1, shell_height_mm) + 1.0);
  // Per kept surface, the layers whose slice plane lies within one stack thickness under its
  // range; the mesh is cut once at all of their planes raised by the stack.
  std::vector<std::vector<std::size_t>> affected(surfaces.size());
  std::vector<double> planes;
  for (std::size_t n = 0; n < surfaces.size(); ++n) {
    const NonplanarSurface& s = surfaces[n];
    if (s.verdict == SurfaceVerdict::Rejected || s.projection.empty()) continue;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      if (!stack_may_take(layers[i], s, thickness)) continue;
      affected[n].push_back(i);
      planes.push_back(layers[i].slice_z_mm + thickness);
    }
  }
  // slice_mesh takes its planes in rising order.
  std::sort(planes.begin(), planes.end());
  planes.erase(std::unique(planes.begin(), planes.end()), planes.end());
  const std::vector<ExPolygons> raised_all = slice_mesh(mesh, planes);
  // What each layer takes from each surface, in the surfaces' order: its stack ('cut'), or
  // only its cover (the layer just under the affected ones may see the cut layer above it as
  // a top). Layers are independent of each other: they are done side by side, each surface
  // in order, as a walk through the surfaces one by one would.
  struct Step {
    std::size_t surface;
    std::size_t piece;  // index into the surface's affected layers
    bool cut;
  };
  std::vector<std::vector<Step>> steps(layers.size());  // in the surfaces' order
  for (std::size_t n = 0; n < surfaces.size(); ++n) {
    if (affected[n].empty()) continue;
    if (affected[n].front() > 0) steps[affected[n].front() - 1].push_back({n, 0, false});
    for (std::size_t k = 0; k < affected[n].size(); ++k) steps[affected[n][k]].push_back({n, k, true});
  }
  // Per surface and affected layer: the planar material around the stack, at its height.
  std::vector<std::vector<ExPolygons>> pieces(surfaces.size());
  for (std::size_t n = 0; n < surfaces.size(); ++n) pieces[n].resize(affected[n].size());
  tbb::parallel_for(std::size_t(0), layers.size(), [&](std::size_t i) {
    for (const Step& step : steps[i]) {
      const NonplanarSurface& s = surfaces[step.surface];
      if (step.cut) {
        const double plane = layers[i].slice_z_mm + thickness;
        const ExPolygons& raised = raised_all[static_cast<std::size_t>(
            std::lower_bound(planes.begin(), planes.end(), plane) - planes.begin())];
        // Simplified like the layer slices: dense contours would slow every later stage. Only
        // the raised islands over the projection can take anything from it.
        const ExPolygons taken =
            diff_ex(s.projection, simplify_ex(islands_near(raised, s.projection, 0), scaled(resolution_mm)));
        slices[i] = diff_ex(slices[i], taken);
      }
      plan.covered[i] = union_ex(plan.covered[i], s.projection);
      // The lower shells keep away from the material beside the stack by at most 'reach':
      // islands farther out do not matter.
      if (step.cut) pieces[step.surface][step.piece] = diff_ex(islands_near(slices[i], s.projection, reach), s.projection);
    }
  });
  // The surfaces' shells, side by side.
  std::vector<std::vector<NonplanarShell>> stacks(surfaces.size());
  tbb::parallel_for(std::size_t(0), surfaces.size(), [&](std::size_t n) {
    const NonplanarSurface& s = surfaces[n];
    if (s.verdict == SurfaceVerdict::Rejected || s.projection.empty()) return;
    ExPolygons beside_pieces;
    for (const ExPolygons& piece : pieces[n]) beside_pieces.insert(beside_pieces.end(), piece.begin(), piece.end());
    // One union of all the pieces: cheaper than growing it layer by layer.
    const ExPolygons beside = union_ex(beside_pieces);
    int home = 0;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      if (layers[i].top_z_mm <= s.z_max_mm + 1e-9) home = static_cast<int>(i);
    }
    for (int shell = 0; shell < shells; ++shell) {
      NonplanarShell np;
      np.surface_id = s.id;
      np.shell = shell;
      np.layer_index = std::max(0, home - shell);
      np.depth_mm = shell * shell_height_mm;
      np.height_mm = shell_height_mm;
      const double keep_away = keep_away_mm(shell, shell_height_mm);
      np.area = keep_away > 0.0 && !beside.empty() ? diff_ex(s.projection, offset_ex(beside, scaled(keep_away)))
                                                   : s.projection;
      stacks[n].push_back(std::move(np));
    }
  });
  for (std::vector<NonplanarShell>& stack : stacks)
    for (NonplanarShell& shell : stack) plan.shells.push_back(std::move(shell));
  return plan;
}

}  // namespace nps
