// Planning and projecting the toolpaths of nonplanar shells.
#include "nonplanar_slicer/nonplanar/shell_toolpaths.hpp"

#include <tbb/parallel_for.h>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/toolpaths/perimeters.hpp"

namespace nps {
namespace {

// How far a projected path may leave the mesh after simplification.
constexpr double kProjectionToleranceMm = 0.002;

}  // namespace

ShellPlan plan_shell(const NonplanarShell& shell, const ToolpathOptions& options) {
  ShellPlan plan;
  plan.layer.index = shell.layer_index + 1;
  plan.layer.bottom_z_mm = 0.0;
  plan.layer.top_z_mm = shell.height_mm;
  plan.layer.slice_z_mm = shell.height_mm / 2;
  plan.options = options;
  plan.options.first_layer_extrusion_width_mm = options.extrusion_width_mm;
  const std::vector<IslandPerimeters> islands =
      generate_perimeters(shell.area, perimeter_options(plan.options, plan.layer));
  LayerSurfaces surfaces;
  for (const IslandPerimeters& island : islands) {
    ExPolygons& target = shell.shell == 0 ? surfaces.top : surfaces.internal_solid;
    target.insert(target.end(), island.fill_area.begin(), island.fill_area.end());
  }
  plan.islands = build_island_paths(plan.layer, islands, surfaces, plan.options);
  return plan;
}

std::vector<ExtrusionPath> shell_toolpaths(const NonplanarShell& shell, ShellPlan plan,
                                           const SurfaceHeightField& surface, Point& position) {
  LayerToolpaths planar = order_layer(plan.layer, {}, std::move(plan.islands), plan.options, position);

  // Paths project independently; the surface is only read.
  tbb::parallel_for(std::size_t(0), planar.paths.size(), [&](std::size_t i) {
    ExtrusionPath& path = planar.paths[i];
    std::vector<Vec2> xy;
    xy.reserve(path.points.size());
    for (const Vec3& p : path.points) xy.emplace_back(p.x(), p.y());
    // On a fine mesh neighbouring facets are nearly coplanar: the split points that stay
    // within a few micrometres of a straight line add G-code, not shape.
    path.points = simplify_path_3d(surface.project_path(xy, shell.depth_mm), kProjectionToleranceMm);
    path.height_mm = shell.height_mm;
    path.nonplanar = true;
    path.surface_depth_mm = shell.depth_mm;
    path.surface_id = shell.surface_id;
  });
  return std::move(planar.paths);
}

}  // namespace nps
