// Layer toolpath assembly: fills per surface type, print order, simplification, lifting to 3D.
#include "nonplanar_slicer/toolpaths/layer_toolpaths.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/toolpaths/ironing.hpp"
#include "nonplanar_slicer/toolpaths/overhang_perimeters.hpp"

namespace nps {

ToolpathOptions toolpath_options(const PrintConfig& config, const Point& seam_reference) {
  ToolpathOptions o;
  o.extrusion_width_mm = config.extrusion_width_mm;
  o.first_layer_extrusion_width_mm = config.first_layer_extrusion_width_mm > 0.0
                                         ? config.first_layer_extrusion_width_mm
                                         : config.extrusion_width_mm;
  o.perimeters = config.perimeters;
  o.external_perimeters_first = config.external_perimeters_first;
  o.gap_fill = config.gap_fill;
  o.infill_overlap_mm = config.infill_overlap_percent / 100.0 * config.extrusion_width_mm;
  o.infill_pattern = config.infill_pattern;
  o.infill_density = config.infill_density_percent / 100.0;
  o.infill_angle_deg = config.infill_angle_deg;
  o.resolution_mm = config.resolution_mm;
  o.seam.position = config.seam_position;
  o.seam.aligned_reference = seam_reference;
  o.ironing = config.ironing;
  o.ironing_spacing_mm = config.ironing_spacing_mm;
  o.ironing_flow = config.ironing_flow_percent / 100.0;
  o.bridge_flow_ratio = config.bridge_flow_ratio;
  return o;
}

double layer_extrusion_width_mm(const ToolpathOptions& options, const Layer& layer) {
  return layer.index == 0 ? options.first_layer_extrusion_width_mm : options.extrusion_width_mm;
}

double line_spacing_mm(double width_mm, double height_mm) {
  // Slic3r's flow model: (width - height) * height + pi * (height / 2)^2 = spacing * height.
  return width_mm - height_mm * (1.0 - M_PI / 4.0);
}

PerimeterOptions perimeter_options(const ToolpathOptions& options, const Layer& layer) {
  PerimeterOptions p;
  p.perimeters = options.perimeters;
  const double width_mm = layer_extrusion_width_mm(options, layer);
  p.width = scaled(width_mm);
  p.spacing = scaled(line_spacing_mm(width_mm, layer.height_mm()));
  p.gap_fill = options.gap_fill;
  return p;
}

namespace {

void add_fill(const ExPolygons& area, ExtrusionRole role, const FillOptions& fill,
              double width_mm, std::vector<PlanarPath>& out) {
  if (area.empty()) return;
  FillPaths paths = fill_area(area, fill);
  for (Polyline& line : paths.lines) out.push_back({role, std::move(line), false, width_mm});
  for (Polygon& loop : paths.loops) out.push_back({role, std::move(loop), true, width_mm});
}

}  // namespace

std::vector<IslandPaths> build_island_paths(const Layer& layer,
                                            const std::vector<IslandPerimeters>& islands,
                                            const LayerSurfaces& surfaces,
                                            const ToolpathOptions& options,
                                            const ExPolygons* ironing_area,
                                            const LayerOverhangs* overhangs) {
  const double width_mm = layer_extrusion_width_mm(options, layer);
  const coord_t spacing = scaled(line_spacing_mm(width_mm, layer.height_mm()));
  FillOptions solid;
  solid.pattern = InfillPattern::Rectilinear;
  solid.density = 1.0;
  // 45 and 135 degrees on alternate layers, so each solid layer crosses the one below.
  solid.angle_deg = options.infill_angle_deg + (layer.index % 2 == 0 ? 0.0 : 90.0);
  solid.spacing = spacing;
  FillOptions sparse = solid;
  sparse.pattern = options.infill_pattern;
  sparse.density = options.infill_density;
  // Patterns that cross themselves keep one direction: their layers must stack.
  if (options.infill_pattern == InfillPattern::Grid || options.infill_pattern == InfillPattern::Gyroid ||
      options.infill_pattern == InfillPattern::Honeycomb) {
    sparse.angle_deg = options.infill_angle_deg;
  }
  sparse.z_mm = layer.slice_z_mm;

  std::vector<IslandPaths> result;
  result.reserve(islands.size());
  for (const IslandPerimeters& island : islands) {
    IslandPaths paths;
    paths.anchor = island.island.contour.empty() ? Point() : island.island.contour.front();
    // Loops by depth: inner to outer (the default: the outer wall is laid against the inner
    // ones) or outer first.
    int depths = 0;
    for (const PerimeterLoop& loop : island.loops) depths = std::max(depths, loop.depth + 1);
    paths.perimeters.resize(static_cast<std::size_t>(depths));
    for (const PerimeterLoop& loop : island.loops) {
      const ExtrusionRole role = loop.depth == 0 ? ExtrusionRole::ExternalPerimeter : ExtrusionRole::Perimeter;
      const int slot = options.external_perimeters_first ? loop.depth : depths - 1 - loop.depth;
      paths.perimeters[static_cast<std::size_t>(slot)].push_back({role, loop.polygon, true, width_mm});
    }
    for (const GapFillLine& gap : island.gap_fill) {
      paths.fills.push_back({ExtrusionRole::GapFill, gap.line, false, gap.width_mm});
    }
    if (overhangs && !overhangs->area.empty()) {
      paths.overhang = intersection_ex(offset_ex(overhangs->area, scaled(0.5 * width_mm)), {island.island});
    }
    const ExPolygons& area = island.fill_area;
    if (!area.empty()) {
      ExPolygons bottom = intersection_ex(surfaces.bottom, area);
      if (overhangs) {
        // Bridges take the bottom over their piece, reaching onto its anchors by a line and under
        // the innermost wall up to its centre line: they are laid first, and the walls along
        // their free sides then lean on their edge lines instead of hanging in the air.
        const ExPolygons reach = offset_ex(area, spacing);
        for (const Bridge& bridge : overhangs->bridges) {
          if (bottom.empty()) break;
          const ExPolygons piece = offset_ex({bridge.area}, scaled(width_mm));
          if (intersection_ex(bottom, piece).empty()) continue;
          FillOptions across = solid;
          across.angle_deg = bridge.angle_deg;
          add_fill(intersection_ex(reach, piece), ExtrusionRole::BridgeInfill, across, width_mm, paths.bridges);
          bottom = diff_ex(bottom, piece);
        }
      }
      add_fill(bottom, ExtrusionRole::BottomSolidInfill, solid, width_mm, paths.fills);
      add_fill(intersection_ex(surfaces.top, area), ExtrusionRole::TopSolidInfill, solid, width_mm, paths.fills);
      add_fill(intersection_ex(surfaces.internal_solid, area), ExtrusionRole::SolidInfill, solid, width_mm, paths.fills);
      // Sparse infill reaches under the innermost wall a little, to bond with it.
      ExPolygons sparse_area = intersection_ex(surfaces.internal, area);
      if (!sparse_area.empty() && options.infill_overlap_mm > 0.0) {
        sparse_area = intersection_ex(offset_ex(sparse_area, scaled(options.infill_overlap_mm)), {island.island});
      }
      add_fill(sparse_area, ExtrusionRole::InternalInfill, sparse, width_mm, paths.fills);
      if (options.ironing != IroningType::Off && !surfaces.top.empty()) {
        ExPolygons top = intersection_ex(surfaces.top, area);
        if (ironing_area) top = intersection_ex(top, *ironing_area);
        // Across the top fill's lines, so the nozzle smooths their ridges.
        paths.ironing = plan_ironing(top, options.ironing_spacing_mm, solid.angle_deg + 90.0, width_mm);
      }
    }
    result.push_back(std::move(paths));
  }
  return result;
}

namespace {

void append_3d(std::vector<PlanarPath>& planar, const Layer& layer, const ToolpathOptions& options,
               LayerToolpaths& out) {
  const double ironing_flow = ironing_flow_factor(options.ironing_flow, options.ironing_spacing_mm,
                                                  layer_extrusion_width_mm(options, layer), layer.height_mm());
  const coord_t tolerance = scaled(options.resolution_mm);
  for (PlanarPath& path : planar) {
    // Loops are already opened at their seam and repeat the first point at the end.
    Polyline simple = simplify_polyline(path.points, tolerance);
    if (simple.size() < 2) continue;
    ExtrusionPath extrusion;
    extrusion.role = path.role;
    extrusion.width_mm = path.width_mm;
    extrusion.height_mm = layer.height_mm();
    extrusion.closed = path.closed;
    if (path.role == ExtrusionRole::Ironing) extrusion.flow_factor = ironing_flow;
    if (path.role == ExtrusionRole::BridgeInfill) extrusion.flow_factor = options.bridge_flow_ratio;
    extrusion.points.reserve(simple.size());
    for (const Point& p : simple) extrusion.points.emplace_back(unscaled(p.X), unscaled(p.Y), layer.top_z_mm);
    out.paths.push_back(std::move(extrusion));
  }
}

double distance2(const Point& a, const Point& b) {
  const double dx = static_cast<double>(a.X - b.X), dy = static_cast<double>(a.Y - b.Y);
  return dx * dx + dy * dy;
}

}  // namespace

LayerToolpaths order_layer(const Layer& layer, std::vector<PlanarPath> skirt_and_brim,
                           std::vector<IslandPaths> islands, const ToolpathOptions& options,
                           Point& position) {
  LayerToolpaths out;
  out.index = layer.index;
  out.z_mm = layer.top_z_mm;
  out.height_mm = layer.height_mm();
  order_nearest(skirt_and_brim, position, options.seam);
  append_3d(skirt_and_brim, layer, options, out);

  std::vector<bool> done(islands.size(), false);
  for (std::size_t step = 0; step < islands.size(); ++step) {
    std::size_t next = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < islands.size(); ++i) {
      if (!done[i] && distance2(islands[i].anchor, position) < best) {
        best = distance2(islands[i].anchor, position);
        next = i;
      }
    }
    done[next] = true;
    IslandPaths& island = islands[next];
    // Bridges first (the walls beside them lean on them); loops keep their depth order, and
    // among loops of one depth the nearest goes first.
    order_nearest(island.bridges, position, options.seam);
    std::vector<PlanarPath> ordered = island.bridges;
    for (std::vector<PlanarPath>& group : island.perimeters) {
      order_nearest(group, position, options.seam);
      for (const PlanarPath& wall : group) {
        for (PlanarPath& piece : split_overhanging(wall, island.overhang)) ordered.push_back(std::move(piece));
      }
    }
    order_nearest(island.fills, position, options.seam);
    ordered.insert(ordered.end(), island.fills.begin(), island.fills.end());
    append_3d(ordered, layer, options, out);
  }
  std::vector<PlanarPath> ironing;
  for (IslandPaths& island : islands) ironing.insert(ironing.end(), island.ironing.begin(), island.ironing.end());
  order_nearest(ironing, position, options.seam);
  append_3d(ironing, layer, options, out);
  return out;
}

}  // namespace nps
