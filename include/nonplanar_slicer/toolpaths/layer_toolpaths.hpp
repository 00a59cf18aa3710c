// Turns a layer's perimeters and classified surfaces into ordered 3D toolpaths.
#pragma once

#include <vector>

#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/slicing/classify_surfaces.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"
#include "nonplanar_slicer/slicing/overhangs.hpp"
#include "nonplanar_slicer/toolpaths/extrusion_path.hpp"
#include "nonplanar_slicer/toolpaths/infill.hpp"
#include "nonplanar_slicer/toolpaths/path_ordering.hpp"
#include "nonplanar_slicer/toolpaths/perimeters.hpp"

namespace nps {

struct ToolpathOptions {
  double extrusion_width_mm = 0.45;
  double first_layer_extrusion_width_mm = 0.45;
  int perimeters = 2;
  bool external_perimeters_first = false;
  bool gap_fill = true;
  double infill_overlap_mm = 0.0;
  InfillPattern infill_pattern = InfillPattern::Rectilinear;
  double infill_density = 0.2;  // 0..1
  double infill_angle_deg = 45.0;
  double resolution_mm = 0.0125;
  SeamOptions seam;
  IroningType ironing = IroningType::Off;
  double ironing_spacing_mm = 0.1;
  double ironing_flow = 0.15;  // 0..1 of a solid layer's volume over the ironed area
  double bridge_flow_ratio = 1.0;  // of a line's volume, for bridge infill
};

// The toolpath options of 'config'; 'seam_reference' is the fixed point aligned seams aim at.
ToolpathOptions toolpath_options(const PrintConfig& config, const Point& seam_reference);

// Line width of 'layer' (the first layer has its own).
double layer_extrusion_width_mm(const ToolpathOptions& options, const Layer& layer);

// Centre distance of neighbouring lines that touch without overlap under the flow model of the
// G-code (a rectangle with round sides: cross-section = spacing * height).
double line_spacing_mm(double width_mm, double height_mm);

// The perimeter options of 'layer'.
PerimeterOptions perimeter_options(const ToolpathOptions& options, const Layer& layer);

// One island's paths before ordering: its loops, gap fill and fills, in role groups.
struct IslandPaths {
  // Loops grouped by depth, the groups in print order (inner to outer, or outer first).
  std::vector<std::vector<PlanarPath>> perimeters;
  std::vector<PlanarPath> fills;       // gap fill and infill, ordered later by proximity
  std::vector<PlanarPath> bridges;     // bridge infill, printed before the walls
  std::vector<PlanarPath> ironing;     // printed after everything else of the layer
  Point anchor;                        // a point of the island, for ordering islands
  // Where walls hang over air (the layer's overhangs grown by half a line): their pieces there
  // print as overhang perimeters.
  ExPolygons overhang;
};

// Builds the unordered paths of every island of a layer. Solid surfaces get 100 % rectilinear
// fill, the direction turning 90 degrees each layer; sparse ones the chosen pattern. With
// ironing on, top surfaces are ironed (only within 'ironing_area' when it is given). With
// 'overhangs', bottoms over a bridge get bridge infill in the bridge's direction and walls over
// an overhang are marked for overhang perimeters.
std::vector<IslandPaths> build_island_paths(const Layer& layer,
                                            const std::vector<IslandPerimeters>& islands,
                                            const LayerSurfaces& surfaces,
                                            const ToolpathOptions& options,
                                            const ExPolygons* ironing_area = nullptr,
                                            const LayerOverhangs* overhangs = nullptr);

// Orders a layer's paths (skirt and brim first, then island by island, nearest first, then
// the ironing of all islands), opens loops at their seams, simplifies (Douglas-Peucker) and lifts them to the layer's height.
// 'position' is where the head is; it ends where the layer ends.
LayerToolpaths order_layer(const Layer& layer, std::vector<PlanarPath> skirt_and_brim,
                           std::vector<IslandPaths> islands, const ToolpathOptions& options,
                           Point& position);

}  // namespace nps
