// Planning and projecting the toolpaths of nonplanar shells.
#include "nonplanar_slicer/nonplanar/shell_toolpaths.hpp"

#include "nonplanar_slicer/toolpaths/perimeters.hpp"

namespace nps {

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

  std::vector<ExtrusionPath> projected;
  projected.reserve(planar.paths.size());
  std::vector<Vec2> xy;
  for (ExtrusionPath& path : planar.paths) {
    xy.clear();
    for (const Vec3& p : path.points) xy.emplace_back(p.x(), p.y());
    path.points = surface.project_path(xy, shell.depth_mm);
    path.height_mm = shell.height_mm;
    path.nonplanar = true;
    path.surface_depth_mm = shell.depth_mm;
    projected.push_back(std::move(path));
  }
  return projected;
}

}  // namespace nps
