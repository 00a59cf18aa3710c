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
  for (const NonplanarSurface& s : surfaces) {
    if (s.verdict == SurfaceVerdict::Rejected || s.projection.empty()) continue;
    // Layers whose slice plane lies within one stack thickness under the surface's range.
    std::vector<std::size_t> affected;
    std::vector<double> planes;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      const double z = layers[i].slice_z_mm;
      if (z > s.z_max_mm || z + thickness < s.z_min_mm) continue;
      affected.push_back(i);
      planes.push_back(z + thickness);
    }
    const std::vector<ExPolygons> raised = slice_mesh(mesh, planes);
    ExPolygons beside;  // planar material around the stack, at the stack's heights
    for (std::size_t k = 0; k < affected.size(); ++k) {
      const std::size_t i = affected[k];
      // Simplified like the layer slices: dense contours would slow every later stage.
      const ExPolygons taken = diff_ex(s.projection, simplify_ex(raised[k], scaled(resolution_mm)));
      slices[i] = diff_ex(slices[i], taken);
      plan.covered[i] = union_ex(plan.covered[i], s.projection);
      beside = union_ex(beside, diff_ex(slices[i], s.projection));
    }
    // The layer just under the affected ones may see the cut layer above it as a top.
    if (!affected.empty() && affected.front() > 0) {
      const std::size_t below = affected.front() - 1;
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
