// Layer-based printhead collision check with clipping of the colliding part of a surface.
#include "nonplanar_slicer/nonplanar/layer_collision_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {
namespace {

// Overlaps smaller than this are rounding between neighbouring polygons, not material.
constexpr double kMinHitAreaMm2 = 1e-2;
// The slices and the projection come from different cuts of the same mesh and differ along the
// surface's border by rounding; material this close to the border belongs to the surface.
constexpr double kBorderToleranceMm = 0.1;

struct SurfacePart {
  // The lowest the surface gets in this part: the slice plane of the layer it is the top of.
  // Measuring from there and up to the top of the material errs on the safe side.
  double z_mm;
  ExPolygons area;
};

ExPolygons drop_specks(ExPolygons areas) {
  areas.erase(std::remove_if(areas.begin(), areas.end(),
                             [](const ExPolygon& e) { return area_mm2(e) < kMinHitAreaMm2; }),
              areas.end());
  return areas;
}

}  // namespace

namespace {

// One walk up the layers with 'own' as the surface: returns what has to be cut away from it and
// sets 'collision_layer' to the first layer that collided (-1: none).
ExPolygons walk_layers(const ExPolygons& own, const NonplanarSurface& s, const std::vector<Layer>& layers,
                       const std::vector<ExPolygons>& slices, const ConeCheckOptions& options,
                       int& collision_layer) {
  const double inverse_tan = 1.0 / std::tan(options.cone_angle_deg * M_PI / 180.0);
  // The head's reach at 'dz' above a printed point; beyond the cone's height it is not modelled.
  auto reach = [&](double dz) { return dz <= options.cone_height_mm ? dz * inverse_tan : -1.0; };
  std::vector<SurfacePart> parts;
  ExPolygons removed;
  const coord_t tolerance = scaled(options.resolution_mm);
  collision_layer = -1;
  const ExPolygons own_with_border = offset_ex(own, scaled(kBorderToleranceMm));
  const coord_t half_border = scaled(kBorderToleranceMm / 2);
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const Layer& layer = layers[i];
    if (layer.top_z_mm <= s.z_min_mm) continue;
    if (layer.slice_z_mm > s.z_max_mm) break;
    // The collider at this layer: the cones over every part of the surface printed lower.
    ExPolygons collider;
    for (const SurfacePart& part : parts) {
      const double r = reach(layer.top_z_mm - part.z_mm);
      if (r < 0.0 || part.area.empty()) continue;
      const ExPolygons cone = offset_ex(part.area, scaled(r));
      collider.insert(collider.end(), cone.begin(), cone.end());
    }
    if (!collider.empty()) {
      // An opening drops slivers along the border thinner than the tolerance.
      const ExPolygons touched = intersection_ex(slices[i], diff_ex(union_ex(collider), own_with_border));
      const ExPolygons hits = drop_specks(opening_ex(touched, half_border, half_border));
      if (!hits.empty()) {
        if (collision_layer < 0) collision_layer = static_cast<int>(i);
        // Cut away every point of the surface whose cone reaches the material hit.
        for (SurfacePart& part : parts) {
          const double r = reach(layer.top_z_mm - part.z_mm);
          if (r < 0.0 || part.area.empty()) continue;
          const ExPolygons danger = offset_ex(hits, scaled(r) + tolerance);
          const ExPolygons cut = intersection_ex(part.area, danger);
          if (cut.empty()) continue;
          removed.insert(removed.end(), cut.begin(), cut.end());
          part.area = diff_ex(part.area, danger);
        }
        removed.insert(removed.end(), hits.begin(), hits.end());
      }
    }
    // This layer's share of the surface: where the layer is a top, inside the projection.
    const ExPolygons above = i + 1 < slices.size() ? slices[i + 1] : ExPolygons{};
    ExPolygons part = intersection_ex(diff_ex(slices[i], above), own);
    if (!removed.empty()) part = diff_ex(part, removed);
    parts.push_back({layer.slice_z_mm, simplify_ex(part, tolerance)});
  }
  return removed;
}

// A clipped-away part prints planar up to the surface: it is material the rest of the surface
// must clear too, so the walk repeats on what is kept until nothing more is cut.
constexpr int kMaxClipPasses = 4;

}  // namespace

void check_layer_collisions(NonplanarSurface& s, const std::vector<Layer>& layers,
                            const std::vector<ExPolygons>& slices, const ConeCheckOptions& options) {
  for (int pass = 0; pass < kMaxClipPasses && !s.projection.empty(); ++pass) {
    int collision_layer = -1;
    const ExPolygons removed = walk_layers(s.projection, s, layers, slices, options, collision_layer);
    if (collision_layer < 0) break;
    if (s.collision_layer < 0) s.collision_layer = collision_layer;
    s.projection = drop_specks(diff_ex(s.projection, union_ex(removed)));
    if (pass + 1 == kMaxClipPasses) s.projection.clear();  // still colliding: give up on it
  }
  if (s.collision_layer < 0) return;
  s.kept_area_mm2 = area_mm2(s.projection);
  char text[200];
  if (s.kept_area_mm2 >= options.min_area_mm2) {
    s.verdict = SurfaceVerdict::Clipped;
    std::snprintf(text, sizeof text, "collision at layer %d: clipped to %.1f of %.1f mm2",
                  s.collision_layer + 1, s.kept_area_mm2, s.area_mm2);
  } else {
    s.verdict = SurfaceVerdict::Rejected;
    std::snprintf(text, sizeof text, "collision at layer %d: %.1f mm2 left, below nonplanar_min_area_mm2 %.1f",
                  s.collision_layer + 1, s.kept_area_mm2, options.min_area_mm2);
    s.kept_area_mm2 = 0.0;
    s.projection.clear();
  }
  s.reason = text;
}

}  // namespace nps
