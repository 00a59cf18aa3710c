// Part support: overhangs and support areas from the config, deferral of what stands on nonplanar surfaces, notes.
#include "nonplanar_slicer/pipeline/part_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/slicing/slice_mesh.hpp"
#include "nonplanar_slicer/toolpaths/support_toolpaths.hpp"

namespace nps {
namespace {

// Overhang below this in all is noise of a faceted mesh: no note.
constexpr double kNoteAreaMm2 = 1.0;
constexpr std::size_t kListedStarts = 5;

bool has_support(const LayerSupport& s) { return !s.empty(); }

// The highest layer at or below 'z' (as make_room homes a surface), -1 below the first.
int home_layer_of(const std::vector<Layer>& layers, double z_mm) {
  int home = -1;
  for (const Layer& layer : layers) {
    if (layer.top_z_mm <= z_mm + 1e-6) home = layer.index;
  }
  return home;
}

// The surface's highest point under a bead of half width 'radius' at 'p' (its centre and four
// points on its edge): on a slope the bead's edge lies over higher ground than its centre, and
// the z gap is kept to that.
double highest_under_bead(const SurfaceHeightField& surface, const Vec3& p, double radius) {
  double highest = p.z();
  const Vec2 c = p.head<2>();
  for (const Vec2& d : {Vec2(radius, 0.0), Vec2(-radius, 0.0), Vec2(0.0, radius), Vec2(0.0, -radius)})
    highest = std::max(highest, surface.height_at(c + d));
  return highest;
}


// Corners of a support piece looked at, at most, per loop: enough to see a piece reach under the
// surface, few enough to keep the height lookups cheap on long contours.
constexpr std::size_t kCornerSamples = 64;

// True when every corner of 'piece' (sampled) lies over a point of 'surface' below 'z_mm': the
// piece stands above the surface, on it or on support standing on it.
bool stands_above(const ExPolygon& piece, const SurfaceHeightField& surface, double z_mm) {
  const auto above = [&](const Polygon& loop) {
    const std::size_t step = std::max<std::size_t>(1, loop.size() / kCornerSamples);
    for (std::size_t k = 0; k < loop.size(); k += step)
      if (surface.height_at(unscaled_point(loop[k])) >= z_mm) return false;
    return true;
  };
  return above(piece.contour) &&
         std::all_of(piece.holes.begin(), piece.holes.end(), [&](const Polygon& hole) { return above(hole); });
}

// Takes out of 'areas' (support of a layer with top 'z_mm') what stands on the surface: the
// pieces inside 'zone' (its projection) that rest on 'below' (support deferred in the layer under
// it), whole, or that stand wholly above 'surface'. A piece resting on deferred support is taken
// whole: a part of it left in its layer would stand beside the column that the head comes down
// to print later. Support under the surface stays: it stands on the bed or on the part below
// the surface, printed long before the surface's shells.
ExPolygons take_standing(ExPolygons& areas, const ExPolygons& zone, const ExPolygons& below,
                         const SurfaceHeightField& surface, double z_mm) {
  if (areas.empty()) return {};
  ExPolygons inside = intersection_ex(areas, zone);
  if (inside.empty()) return {};
  ExPolygons taken;
  for (ExPolygon& piece : inside) {
    const bool on_deferred = !below.empty() && !intersection_ex({piece}, below).empty();
    if (on_deferred || stands_above(piece, surface, z_mm)) taken.push_back(std::move(piece));
  }
  if (taken.empty()) return {};
  taken = union_ex(taken);
  areas = diff_ex(areas, taken);
  return taken;
}

}  // namespace

PartSupport plan_part_support(const PrintConfig& c, const TriangleMesh& mesh, const std::vector<Layer>& layers,
                              const std::vector<ExPolygons>& slices) {
  PartSupport support;
  OverhangOptions overhang;
  overhang.threshold_deg = c.support_threshold_deg;
  overhang.extrusion_width_mm = c.extrusion_width_mm;
  overhang.bridge_max_length_mm = c.bridge_max_length_mm;
  support.overhangs = find_overhangs(slices, layers, overhang);
  support.summary = summarize_overhangs(support.overhangs);
  support.areas.assign(layers.size(), LayerSupport());
  if (c.support == SupportMode::Off || support.summary.unsupported_area_mm2 <= 0.0) return support;
  // The part cut z_distance below each layer: sloped and rounded tops between two layer cuts.
  std::vector<double> planes;
  std::vector<std::size_t> planned;
  for (const Layer& layer : layers) {
    const double z = support_gap_slice_z(layer, c.support_z_distance_mm);
    if (z <= 0.0) continue;
    planes.push_back(z);
    planned.push_back(static_cast<std::size_t>(layer.index));
  }
  std::vector<ExPolygons> gap_slices(layers.size());
  const std::vector<ExPolygons> cut = slice_mesh(mesh, planes);
  for (std::size_t k = 0; k < cut.size(); ++k) gap_slices[planned[k]] = simplify_ex(cut[k], scaled(c.resolution_mm));
  SupportAreaOptions options;
  options.buildplate_only = c.support == SupportMode::BuildplateOnly;
  options.z_distance_mm = c.support_z_distance_mm;
  options.xy_distance_mm = c.support_xy_distance_mm;
  options.interface_layers = c.support_interface_layers;
  options.extrusion_width_mm = c.extrusion_width_mm;
  support.areas = plan_support_areas(layers, slices, gap_slices, support.overhangs, options);
  return support;
}

void defer_support_on_surfaces(PartSupport& support, const TriangleMesh& mesh,
                               const std::vector<NonplanarSurface>& surfaces, const std::vector<Layer>& layers) {
  if (std::none_of(support.areas.begin(), support.areas.end(), has_support)) return;
  for (const NonplanarSurface& s : surfaces) {
    if (s.verdict == SurfaceVerdict::Rejected || s.found_projection.empty()) continue;
    DeferredSupport deferred;
    deferred.surface_id = s.id;
    deferred.home_layer = home_layer_of(layers, s.z_max_mm);
    deferred.surface_area = s.found_projection;
    if (deferred.home_layer < 0) continue;
    const SurfaceHeightField surface(mesh, s.facets);
    ExPolygons below;  // the support deferred in the layer below: what stands on it waits too
    for (int i = 0; i <= deferred.home_layer && i < static_cast<int>(support.areas.size()); ++i) {
      LayerSupport& here = support.areas[static_cast<std::size_t>(i)];
      // Strictly the layer's top: a thin sheet of the part (an auger's flight) stands over
      // support less than a layer below the surface, and must find that support printed first.
      const double top = layers[static_cast<std::size_t>(i)].top_z_mm;
      LayerSupport moved;
      moved.body = take_standing(here.body, s.found_projection, below, surface, top);
      moved.interface = take_standing(here.interface, s.found_projection, below, surface, top);
      below = union_ex(moved.body, moved.interface);
      if (!moved.empty()) deferred.layers.emplace_back(i, std::move(moved));
    }
    if (!deferred.layers.empty()) support.deferred.push_back(std::move(deferred));
  }
}

void restore_support_off_kept(PartSupport& support, const std::vector<NonplanarSurface>& surfaces,
                                 double reach_mm) {
  for (DeferredSupport& d : support.deferred) {
    const auto s = std::find_if(surfaces.begin(), surfaces.end(), [&](const NonplanarSurface& x) { return x.id == d.surface_id; });
    const bool rejected = s == surfaces.end() || s->verdict == SurfaceVerdict::Rejected;
    if (!rejected && s->verdict != SurfaceVerdict::Clipped) continue;
    // Of a rejected surface nothing is kept: all of its support goes back.
    const ExPolygons near_kept = rejected ? ExPolygons{} : offset_ex(s->projection, scaled(reach_mm));
    for (auto& [index, moved] : d.layers) {
      LayerSupport back;
      back.body = diff_ex(moved.body, near_kept);
      back.interface = diff_ex(moved.interface, near_kept);
      if (back.empty()) continue;
      LayerSupport& here = support.areas[static_cast<std::size_t>(index)];
      here.body = union_ex(here.body, back.body);
      here.interface = union_ex(here.interface, back.interface);
      moved.body = intersection_ex(moved.body, near_kept);
      moved.interface = intersection_ex(moved.interface, near_kept);
    }
    d.layers.erase(std::remove_if(d.layers.begin(), d.layers.end(), [](const auto& l) { return l.second.empty(); }),
                   d.layers.end());
  }
  support.deferred.erase(std::remove_if(support.deferred.begin(), support.deferred.end(),
                                        [](const DeferredSupport& d) { return d.layers.empty(); }),
                         support.deferred.end());
}

std::vector<ExPolygons> slices_with_support(const std::vector<ExPolygons>& slices, const PartSupport& support) {
  std::vector<ExPolygons> out = slices;
  for (std::size_t i = 0; i < out.size() && i < support.areas.size(); ++i) {
    const LayerSupport& s = support.areas[i];
    if (s.empty()) continue;
    ExPolygons all = out[i];
    all.insert(all.end(), s.body.begin(), s.body.end());
    all.insert(all.end(), s.interface.begin(), s.interface.end());
    out[i] = union_ex(all);
  }
  return out;
}

std::vector<PlanarPath> support_paths_of_layer(const PartSupport& support, const Layer& layer, const PrintConfig& c) {
  const std::size_t i = static_cast<std::size_t>(layer.index);
  if (i >= support.areas.size() || support.areas[i].empty()) return {};
  return plan_support_paths(support.areas[i], layer.index, layer.height_mm(), support_path_options(c));
}

std::vector<LayerToolpaths> deferred_support_toolpaths(const DeferredSupport& deferred, const std::vector<Layer>& layers,
                                                       const SurfaceHeightField& surface, const PrintConfig& c,
                                                       Point& position) {
  std::vector<LayerToolpaths> out;
  const SupportPathOptions options = support_path_options(c);
  SeamOptions seam;
  seam.position = SeamPosition::Nearest;
  const coord_t tolerance = scaled(c.resolution_mm);
  for (const auto& [index, areas] : deferred.layers) {
    const Layer& layer = layers[static_cast<std::size_t>(index)];
    std::vector<PlanarPath> paths = plan_support_paths(areas, index, layer.height_mm(), options);
    order_nearest(paths, position, seam);
    LayerToolpaths toolpaths;
    toolpaths.index = layer.index;
    toolpaths.z_mm = layer.top_z_mm;
    toolpaths.height_mm = layer.height_mm();
    for (const PlanarPath& path : paths) {
      const Polyline simple = simplify_polyline(path.points, tolerance);
      if (simple.size() < 2) continue;
      std::vector<Vec2> xy;
      for (const Point& p : simple) xy.push_back(unscaled_point(p));
      // Split at the surface's facet edges, so a first layer over it can follow it.
      const std::vector<Vec3> over = surface.project_path(xy, 0.0);
      ExtrusionPath extrusion;
      extrusion.role = path.role;
      extrusion.width_mm = path.width_mm;
      extrusion.height_mm = layer.height_mm();
      for (const Vec3& p : over) {
        double z = layer.top_z_mm;
        // Where the gap above the surface starts inside this layer, the column starts here:
        // its bead lies z gap above the surface instead of in the air of the layer's bottom.
        if (contains(deferred.surface_area, scaled_point(p.x(), p.y()))) {
          const double first = highest_under_bead(surface, p, 0.5 * path.width_mm) + c.support_z_distance_mm + layer.height_mm();
          if (first > layer.bottom_z_mm + 1e-6) z = std::min(z, first);
        }
        extrusion.points.emplace_back(p.x(), p.y(), z);
      }
      toolpaths.paths.push_back(std::move(extrusion));
    }
    if (!toolpaths.paths.empty()) out.push_back(std::move(toolpaths));
  }
  return out;
}

std::string support_note(const PartSupport& support, const std::vector<Layer>& layers, const PrintConfig& c) {
  const OverhangSummary& s = support.summary;
  std::string note;
  char text[256];
  if (s.unsupported_area_mm2 >= kNoteAreaMm2) {
    std::string starts;
    for (std::size_t k = 0; k < s.start_layers.size() && k < kListedStarts; ++k) {
      const Layer& layer = layers[static_cast<std::size_t>(s.start_layers[k])];
      std::snprintf(text, sizeof text, "%s%d (z %.2f mm)", k == 0 ? "" : ", ", layer.index + 1, layer.top_z_mm);
      starts += text;
    }
    if (s.start_layers.size() > kListedStarts) starts += " and " + std::to_string(s.start_layers.size() - kListedStarts) + " more";
    if (c.support == SupportMode::Off) {
      std::snprintf(text, sizeof text,
                    "support: %.1f mm2 of the part overhang more than support_threshold_deg = %.0f deg with nothing "
                    "under them, starting at layer ",
                    s.unsupported_area_mm2, c.support_threshold_deg);
      note = text + starts + "; they print on air: set support: everywhere (or buildplate_only) to print support under them";
    } else {
      std::snprintf(text, sizeof text, "support: %.1f mm2 of overhang (more than %.0f deg) get support (%s), from layer ",
                    s.unsupported_area_mm2, c.support_threshold_deg,
                    c.support == SupportMode::Everywhere ? "everywhere" : "buildplate_only");
      note = text + starts;
    }
  }
  if (s.bridges > 0) {
    std::snprintf(text, sizeof text, "%sbridges: %d overhang piece(s) rest on material at both ends and print as bridge infill",
                  note.empty() ? "" : "; ", s.bridges);
    note += text;
  }
  return note;
}

}  // namespace nps
