// Top/bottom detection by differences with neighbouring layers, and shell propagation.
#include "nonplanar_slicer/slicing/classify_surfaces.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {
namespace {

// Top areas smaller than this are treated as slivers of a wall, not as a skin.
constexpr double kMinSkinAreaMm2 = 0.05;

ExPolygons drop_slivers(ExPolygons areas) {
  areas.erase(std::remove_if(areas.begin(), areas.end(),
                             [](const ExPolygon& e) { return area_mm2(e) < kMinSkinAreaMm2; }),
              areas.end());
  return areas;
}

}  // namespace

std::vector<LayerSurfaces> classify_surfaces(const std::vector<ExPolygons>& slices,
                                             const std::vector<ExPolygons>& fill_areas,
                                             const ClassifyOptions& options,
                                             const std::vector<ExPolygons>& covered) {
  const std::size_t n = slices.size();
  // Tops and bottoms of the whole slice, before the perimeters take their share: on a shallow
  // slope each layer's top is a strip mostly under the walls, but the shells it asks for in
  // the layers below reach into their fill areas.
  std::vector<ExPolygons> raw_top(n), raw_bottom(n), top(n), bottom(n), under_walls(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    const ExPolygons above = i + 1 < n ? slices[i + 1] : ExPolygons{};
    const ExPolygons below = i > 0 ? slices[i - 1] : ExPolygons{};
    if (options.top_solid_layers > 0) {
      raw_top[i] = diff_ex(slices[i], above);
      if (i < covered.size() && !covered[i].empty()) {
        raw_top[i] = diff_ex(raw_top[i], covered[i]);
        // Under a stack the layers step up without tops, so the walls of the layer above stand
        // on this layer's fill where the step is wider than the walls: that fill is solid.
        if (i + 1 < n) {
          // The cover is small: cut down to it first, then to the walls above.
          const ExPolygons covered_fill = intersection_ex(covered[i], fill_areas[i]);
          under_walls[i] =
              drop_slivers(diff_ex(intersection_ex(covered_fill, slices[i + 1]), fill_areas[i + 1]));
        }
      }
      top[i] = drop_slivers(intersection_ex(raw_top[i], fill_areas[i]));
    }
    if (options.bottom_solid_layers > 0) {
      raw_bottom[i] = diff_ex(slices[i], below);
      bottom[i] = drop_slivers(intersection_ex(raw_bottom[i], fill_areas[i]));
    }
  });

  std::vector<LayerSurfaces> surfaces(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    LayerSurfaces& s = surfaces[i];
    // A layer is a top only where it is not also a bottom on the first layer (bottoms win: a
    // single-layer part prints its bottom on the bed).
    s.bottom = bottom[i];
    s.top = diff_ex(top[i], s.bottom);
    ExPolygons shells;
    const int up = options.top_solid_layers, down = options.bottom_solid_layers;
    for (int k = 1; k < up && i + static_cast<std::size_t>(k) < n; ++k) {
      const ExPolygons& t = raw_top[i + static_cast<std::size_t>(k)];
      shells.insert(shells.end(), t.begin(), t.end());
    }
    for (int k = 1; k < down && static_cast<std::size_t>(k) <= i; ++k) {
      const ExPolygons& b = raw_bottom[i - static_cast<std::size_t>(k)];
      shells.insert(shells.end(), b.begin(), b.end());
    }
    const ExPolygons skins = union_ex(s.top, s.bottom);
    shells.insert(shells.end(), under_walls[i].begin(), under_walls[i].end());
    if (!shells.empty()) {
      s.internal_solid = drop_slivers(diff_ex(intersection_ex(union_ex(shells), fill_areas[i]), skins));
    }
    ExPolygons sparse = diff_ex(fill_areas[i], union_ex(skins, s.internal_solid));
    for (ExPolygon& e : sparse) {
      if (area_mm2(e) < options.min_sparse_area_mm2) {
        s.internal_solid.push_back(std::move(e));
      } else if (options.sparse_infill) {
        s.internal.push_back(std::move(e));
      }
    }
  });
  return surfaces;
}

}  // namespace nps
