// Relocation of the top shells under nonplanar surfaces to nonplanar stacks.
#include "nonplanar_slicer/nonplanar/make_room.hpp"

#include <algorithm>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/slicing/slice_mesh.hpp"

namespace nps {
namespace {

// Added to a lower shell's distance from planar material beside it.
constexpr double kBorderMarginMm = 0.1;

}  // namespace

RoomPlan make_room(const TriangleMesh& mesh, const std::vector<Layer>& layers,
                   std::vector<ExPolygons>& slices, const std::vector<NonplanarSurface>& surfaces,
                   int shells, double shell_height_mm, double resolution_mm) {
  RoomPlan plan;
  plan.covered.resize(layers.size());
  if (shells <= 0 || layers.empty()) return plan;
  const double thickness = shells * shell_height_mm;
  // Per kept surface, the layers whose slice plane lies within one stack thickness under its
  // range; the mesh is cut once at all of their planes raised by the stack.
  std::vector<std::vector<std::size_t>> affected(surfaces.size());
  std::vector<double> planes;
  for (std::size_t n = 0; n < surfaces.size(); ++n) {
    const NonplanarSurface& s = surfaces[n];
    if (s.verdict == SurfaceVerdict::Rejected || s.projection.empty()) continue;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      const double z = layers[i].slice_z_mm;
      if (z > s.z_max_mm || z + thickness < s.z_min_mm) continue;
      affected[n].push_back(i);
      planes.push_back(z + thickness);
    }
  }
  // slice_mesh takes its planes in rising order.
  std::sort(planes.begin(), planes.end());
  planes.erase(std::unique(planes.begin(), planes.end()), planes.end());
  const std::vector<ExPolygons> raised_all = slice_mesh(mesh, planes);
  for (std::size_t n = 0; n < surfaces.size(); ++n) {
    const NonplanarSurface& s = surfaces[n];
    if (s.verdict == SurfaceVerdict::Rejected || s.projection.empty()) continue;
    ExPolygons beside;  // planar material around the stack, at the stack's heights
    for (const std::size_t i : affected[n]) {
      const double plane = layers[i].slice_z_mm + thickness;
      const ExPolygons& raised =
          raised_all[static_cast<std::size_t>(std::lower_bound(planes.begin(), planes.end(), plane) - planes.begin())];
      // Simplified like the layer slices: dense contours would slow every later stage.
      const ExPolygons taken = diff_ex(s.projection, simplify_ex(raised, scaled(resolution_mm)));
      slices[i] = diff_ex(slices[i], taken);
      plan.covered[i] = union_ex(plan.covered[i], s.projection);
      beside = union_ex(beside, diff_ex(slices[i], s.projection));
    }
    // The layer just under the affected ones may see the cut layer above it as a top.
    if (!affected[n].empty() && affected[n].front() > 0) {
      const std::size_t below = affected[n].front() - 1;
      plan.covered[below] = union_ex(plan.covered[below], s.projection);
    }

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
      // A lower shell runs its depth below the planar material beside the stack, which stands
      // up to half a layer above the surface: it keeps away from it by that height plus a
      // margin (a 45 degree nozzle clears a step as high as it is away).
      const double keep_away = shell == 0 ? 0.0 : np.depth_mm + 0.5 * shell_height_mm + kBorderMarginMm;
      np.area = keep_away > 0.0 && !beside.empty() ? diff_ex(s.projection, offset_ex(beside, scaled(keep_away)))
                                                   : s.projection;
      plan.shells.push_back(std::move(np));
    }
  }
  return plan;
}

}  // namespace nps
