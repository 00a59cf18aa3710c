// Overhangs and bridges per layer: what of a layer has nothing under it within the support angle.
#pragma once

#include <vector>

#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"

namespace nps {

struct OverhangOptions {
  // The steepest wall, from vertical, that holds itself: a layer may stand out over the one
  // below by the rise between their cuts x tan(threshold_deg).
  double threshold_deg = 50.0;
  double extrusion_width_mm = 0.45;
  // Overhang pieces smaller than this are facet noise, not overhangs.
  double min_area_mm2 = 0.05;
  // A piece whose bridge lines span farther over air than this is supported, not bridged (0: any span).
  double bridge_max_length_mm = 0.0;
};

// An overhang piece that rests on material at two or more separate places: lines across it in
// 'angle_deg' (from +x) start and end on material, so it is printed as a bridge, not supported.
struct Bridge {
  ExPolygon area;
  double angle_deg = 0.0;
  double anchored_fraction = 0.0;  // of the line length in that direction, anchored at both ends
  double span_mm = 0.0;            // the longest anchored line's length over air
};

struct LayerOverhangs {
  ExPolygons area;               // every overhang of the layer (bridges included)
  std::vector<Bridge> bridges;   // the pieces of 'area' that are bridges
  ExPolygons unsupported;        // 'area' without the bridges: what needs support
  // The layer's whole step out over the layer below where it needs support (the overhang plus
  // the strip the support angle would have held): over the layers, the underside seen from below.
  // Support carries this, so the steps of a slope join into one area under it.
  ExPolygons underside;
};

// The overhangs of every layer of 'slices' (the full part, before any room is made for
// nonplanar shells) planned on 'layers'. The first layer lies on the bed and has none.
std::vector<LayerOverhangs> find_overhangs(const std::vector<ExPolygons>& slices, const std::vector<Layer>& layers,
                                           const OverhangOptions& options);

// What needs support in all: its area (mm^2, the layers' undersides summed, which for a sloped
// underside is its area seen from below) and the layers where an unsupported region starts (nothing
// unsupported in the layer below it there), lowest first.
struct OverhangSummary {
  double unsupported_area_mm2 = 0.0;
  std::vector<int> start_layers;
  int bridges = 0;
};
OverhangSummary summarize_overhangs(const std::vector<LayerOverhangs>& overhangs);

}  // namespace nps
