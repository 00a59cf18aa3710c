// plan_sequential: parts planned one by one, joined in print order, checked against the gantry.
#include "nonplanar_slicer/pipeline/sequential_print.hpp"

#include <algorithm>
#include <cstdio>

#include "nonplanar_slicer/collision/head_collision_check.hpp"
#include "nonplanar_slicer/collision/printer_underside.hpp"
#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/pipeline/head_review.hpp"

namespace nps {
namespace {

// Appends 'part' to 'joined': its layers after the ones there, its surfaces with new ids.
void append_part(SliceResult& joined, SliceResult part, bool first) {
  int surface_offset = 0;
  for (const NonplanarSurface& s : joined.surfaces) surface_offset = std::max(surface_offset, s.id + 1);
  const int layer_offset = static_cast<int>(joined.toolpaths.size());
  for (NonplanarSurface& s : part.surfaces) s.id += surface_offset;
  for (LayerToolpaths& layer : part.toolpaths) {
    layer.index += layer_offset;
    if (!first) {  // one skirt, around the first part, primes the nozzle
      layer.paths.erase(std::remove_if(layer.paths.begin(), layer.paths.end(),
                                       [](const ExtrusionPath& p) { return p.role == ExtrusionRole::Skirt; }),
                        layer.paths.end());
    }
    for (ExtrusionPath& path : layer.paths) {
      if (path.surface_id >= 0) path.surface_id += surface_offset;
    }
  }
  for (Layer& layer : part.layers) layer.index += layer_offset;
  for (HeadCollision& c : part.head_collisions) {
    if (c.surface_id >= 0) c.surface_id += surface_offset;
    c.layer += layer_offset;
  }
  auto move_into = [](auto& to, auto& from) {
    to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
  };
  move_into(joined.layers, part.layers);
  move_into(joined.slices, part.slices);
  move_into(joined.surfaces, part.surfaces);
  move_into(joined.toolpaths, part.toolpaths);
  move_into(joined.head_collisions, part.head_collisions);
  move_into(joined.notes, part.notes);
  joined.reachability_passes = std::max(joined.reachability_passes, part.reachability_passes);
  if (!joined.head) joined.head = part.head;
  joined.slice_report.open_chains_closed += part.slice_report.open_chains_closed;
  joined.slice_report.open_chains_dropped += part.slice_report.open_chains_dropped;
  if (first) {
    joined.part_bounds = part.part_bounds;
  } else {
    joined.part_bounds.min = joined.part_bounds.min.cwiseMin(part.part_bounds.min);
    joined.part_bounds.max = joined.part_bounds.max.cwiseMax(part.part_bounds.max);
  }
}

// The layers the head check walks for part 'k': every extrusion of the parts before it (they
// fill the printed volume), then the outer perimeters of part k every 'every_mm' of height,
// marked as paths to test. Part k's own material is left out: only the others can be hit.
std::vector<LayerToolpaths> gantry_check_layers(const std::vector<SliceResult>& parts, std::size_t k,
                                                double every_mm) {
  std::vector<LayerToolpaths> layers;
  for (std::size_t j = 0; j < k; ++j) {
    for (LayerToolpaths layer : parts[j].toolpaths) {
      for (ExtrusionPath& path : layer.paths) path.nonplanar = false;  // material, not tested
      layers.push_back(std::move(layer));
    }
  }
  double next_z = -1.0;
  const std::vector<LayerToolpaths>& own = parts[k].toolpaths;
  for (std::size_t i = 0; i < own.size(); ++i) {
    // The outer perimeters every 'every_mm' of height (and at the top); the nonplanar shells,
    // which reach the part's top surface, at every layer.
    const bool sampled = own[i].z_mm >= next_z || i + 1 == own.size();
    if (sampled) next_z = own[i].z_mm + every_mm;
    LayerToolpaths probe;
    probe.index = own[i].index;
    probe.z_mm = own[i].z_mm;
    probe.height_mm = own[i].height_mm;
    for (const ExtrusionPath& path : own[i].paths) {
      // A later part's skirt is not printed (append_part keeps the first part's only); its brim is.
      const bool outline = path.role == ExtrusionRole::ExternalPerimeter || path.role == ExtrusionRole::Brim;
      if (!path.nonplanar && !(sampled && outline)) continue;
      ExtrusionPath tested = path;
      tested.nonplanar = true;
      tested.surface_id = static_cast<int>(k);
      tested.width_mm = 0.0;  // adds no material: only the other parts are obstacles
      probe.paths.push_back(std::move(tested));
    }
    if (!probe.paths.empty()) layers.push_back(std::move(probe));
  }
  return layers;
}

}  // namespace

SliceResult plan_sequential(const std::vector<TriangleMesh>& placed, const std::vector<std::string>& names,
                            const Slicer& slicer, const PrinterModel& printer, const ProgressCallback& progress,
                            double check_every_mm) {
  std::vector<SliceResult> parts;
  for (std::size_t k = 0; k < placed.size(); ++k) {
    try {
      parts.push_back(slicer.plan(placed[k], progress));
    } catch (const InputError& error) {
      throw InputError("part '" + names[k] + "': " + error.what());
    }
  }
  HeadCheckOptions options = head_check_options(slicer.config());
  options.check_travel = false;
  for (std::size_t k = 1; k < parts.size(); ++k) {
    report_progress(progress, {"sequential check", 0.86, -1});
    const std::vector<HeadCollision> hits = check_head_collisions(gantry_check_layers(parts, k, check_every_mm), printer, options);
    if (hits.empty()) continue;
    const HeadCollision& hit = hits.front();
    char where[200];
    std::snprintf(where, sizeof where, "at z = %.2f mm its link '%s' would hit them at (%.1f, %.1f, %.1f)",
                  hit.tip_mm.z(), hit.link.c_str(), hit.contact_mm.x(), hit.contact_mm.y(), hit.contact_mm.z());
    std::string before;
    for (std::size_t j = 0; j < k; ++j) before += (j > 0 ? ", '" : "'") + names[j] + "'";
    throw InputError("sequential printing: the printhead printing part '" + names[k] + "' clears no room for " +
                     before + " printed before it: " + where +
                     "; place the parts farther apart, print the lower parts first, or set sequential_printing: false "
                     "to print them together layer by layer");
  }
  SliceResult joined;
  for (std::size_t k = 0; k < parts.size(); ++k) append_part(joined, std::move(parts[k]), k == 0);
  return joined;
}

SequentialGaps sequential_gaps(const PrinterModel& printer, const PrintConfig& config, double earlier_height_mm) {
  const double cell = config.collision_voxel_mm;
  // The tip at the bed's far corner: the head's links follow it, but a gantry rod that stays put
  // along an axis then reaches back over the whole bed, as it does wherever the tip is.
  const Vec3 far_corner(config.bed_size_mm[0], config.bed_size_mm[1], 0.0);
  const LowPrinterShapes shapes(printer, far_corner, cell, earlier_height_mm);
  const OffsetBox box = shapes.offset_box(cell);
  SequentialGaps gaps;
  gaps.x_mm = gaps.y_mm = config.part_spacing_mm;
  if (box.empty()) return gaps;
  gaps.x_mm = std::max(gaps.x_mm, (-box.x0 + 1) * cell);
  gaps.y_mm = std::max(gaps.y_mm, (-box.y0 + 1) * cell);
  return gaps;
}

}  // namespace nps
