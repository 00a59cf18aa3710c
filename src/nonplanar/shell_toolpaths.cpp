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

std::vector<ExtrusionPath> plan_shell_toolpaths(const NonplanarShell& shell,
                                                const SurfaceHeightField& surface,
                                                const ToolpathOptions& options, Point& position) {
  // A stand-in planar layer of the shell's height: its index sets the fill direction.
  Layer layer;
  layer.index = shell.layer_index + 1;
  layer.bottom_z_mm = 0.0;
  layer.top_z_mm = shell.height_mm;
  layer.slice_z_mm = shell.height_mm / 2;
  ToolpathOptions shell_options = options;
  shell_options.first_layer_extrusion_width_mm = options.extrusion_width_mm;
  const std::vector<IslandPerimeters> islands =
      generate_perimeters(shell.area, perimeter_options(shell_options, layer));
  LayerSurfaces surfaces;
  for (const IslandPerimeters& island : islands) {
    ExPolygons& target = shell.shell == 0 ? surfaces.top : surfaces.internal_solid;
    target.insert(target.end(), island.fill_area.begin(), island.fill_area.end());
  }
  std::vector<IslandPaths> paths = build_island_paths(layer, islands, surfaces, shell_options);
  LayerToolpaths planar = order_layer(layer, {}, std::move(paths), shell_options, position);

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
