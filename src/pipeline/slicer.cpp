// The slicing pipeline: placement, slicing, perimeters, classification, fill, order, G-code.
#include "nonplanar_slicer/pipeline/slicer.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>

#include "nonplanar_slicer/common/deadline.hpp"
#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "nonplanar_slicer/nonplanar/make_room.hpp"
#include "nonplanar_slicer/nonplanar/reachability.hpp"
#include "nonplanar_slicer/nonplanar/shell_toolpaths.hpp"
#include "nonplanar_slicer/nonplanar/z_contouring.hpp"
#include "nonplanar_slicer/pipeline/head_review.hpp"
#include "nonplanar_slicer/pipeline/part_support.hpp"
#include "nonplanar_slicer/slicing/classify_surfaces.hpp"
#include "nonplanar_slicer/toolpaths/ironing.hpp"
#include "nonplanar_slicer/toolpaths/layer_toolpaths.hpp"
#include "nonplanar_slicer/toolpaths/skirt_brim.hpp"

namespace nps {
namespace {

Placement placement_of(const PrintConfig& config) {
  Placement p;
  p.scale = config.scale;
  p.rotation_deg = Vec3(config.rotation_deg[0], config.rotation_deg[1], config.rotation_deg[2]);
  p.translation_mm = Vec3(config.translation_mm[0], config.translation_mm[1], config.translation_mm[2]);
  p.center_on_bed = config.center_on_bed;
  return p;
}

void check_fits_bed(const BoundingBox3& b, const PrintConfig& config) {
  const BedFit fit = check_bed_fit(b, config);
  if (fit.problem.empty()) return;
  if (fit.off_bed) throw InputError("the placed part " + fit.problem + "; scale it down or move it");
  throw InputError("the part " + fit.problem);
}

std::string format_mm(double value) {
  char text[48];
  std::snprintf(text, sizeof text, "%.3g mm", value);
  return text;
}

// A G-code of nothing but a skirt is no answer: refuse when slicing left no contour at all.
void check_something_to_print(const SliceResult& result, const PrintConfig& c) {
  const bool any = std::any_of(result.slices.begin(), result.slices.end(), [](const ExPolygons& s) { return !s.empty(); });
  if (any) return;
  const std::size_t dropped = result.slice_report.open_chains_dropped;
  const std::string layers = std::to_string(result.slices.size()) + " layer(s)";
  if (dropped > 0) {
    throw InputError("nothing to print: slicing left no closed contour on any of the part's " + layers + "; " +
                     std::to_string(dropped) +
                     " contour piece(s) could not be closed because the mesh has open edges (holes, missing "
                     "facets or a surface without volume); repair the mesh into a closed solid");
  }
  throw InputError("nothing to print: the part's cross-sections on all " + layers +
                   " are smaller than the slicer's resolution (resolution_mm = " + format_mm(c.resolution_mm) +
                   "); scale the part up");
}

std::vector<PlanarPath> first_layer_adhesion(const PrintConfig& config, const ExPolygons& first_slice,
                                             double width_mm) {
  std::vector<PlanarPath> paths;
  const coord_t width = scaled(width_mm);
  const coord_t spacing = scaled(line_spacing_mm(width_mm, config.first_layer_height_mm));
  const Polygons brim = make_brim(first_slice, scaled(config.brim_width_mm), width, spacing);
  ExPolygons outline = first_slice;
  if (!brim.empty()) outline = union_ex(outline, union_ex(brim));
  for (const Polygon& loop : make_skirt(outline, config.skirts, scaled(config.skirt_distance_mm), spacing)) {
    paths.push_back({ExtrusionRole::Skirt, loop, true, width_mm});
  }
  for (const Polygon& loop : brim) paths.push_back({ExtrusionRole::Brim, loop, true, width_mm});
  return paths;
}

// Finds the nonplanar surfaces, keeps what 'head' can reach of them and makes room for them;
// notes say why when none is printed.
// The support standing on the surfaces waits for their shells; the rest is material the head meets.
// 'alongside' runs while the head's reach is checked, with the layers (true) that making room
// for the candidate surfaces cannot change.
RoomPlan plan_nonplanar(const PrintConfig& c, const TriangleMesh& mesh, const HeadUnderside* head,
                        SliceResult& result, PartSupport& support,
                        const std::function<void(const std::vector<char>&)>& alongside) {
  if (!c.nonplanar_layers) return {};
  if (c.top_solid_layers == 0) {
    result.notes.push_back("nonplanar: top_solid_layers = 0 leaves no top shell to print nonplanar; sliced planar");
    return {};
  }
  SurfaceFindOptions find;
  find.max_angle_deg = c.nonplanar_max_angle_deg;
  find.max_height_mm = c.nonplanar_max_height_mm;
  find.min_area_mm2 = c.nonplanar_min_area_mm2;
  find.resolution_mm = c.resolution_mm;
  result.surfaces = find_candidate_surfaces(mesh, find);
  defer_support_on_surfaces(support, mesh, result.surfaces, result.layers);
  // The check only rejects or clips candidates, so the layers their stacks may take now are all
  // that making room can change after it.
  std::vector<char> untouched(result.layers.size(), 1);
  for (std::size_t i = 0; i < result.layers.size(); ++i)
    for (const NonplanarSurface& s : result.surfaces)
      if (s.verdict != SurfaceVerdict::Rejected && stack_may_take(result.layers[i], s, c.top_solid_layers * c.layer_height_mm))
        untouched[i] = 0;
  ReachabilityResult reach;
  if (head) {
    ReachabilityOptions options;
    options.shells = c.top_solid_layers;
    options.shell_height_mm = c.layer_height_mm;
    options.min_area_mm2 = c.nonplanar_min_area_mm2;
    reach = check_reachability(mesh, result.layers, slices_with_support(result.slices, support), result.surfaces,
                               *head, options, [&] { alongside(untouched); });
    result.reachability_passes = reach.passes;
  } else {
    alongside(untouched);
  }
  const auto printed = std::count_if(result.surfaces.begin(), result.surfaces.end(),
                                     [](const NonplanarSurface& s) { return s.verdict != SurfaceVerdict::Rejected; });
  if (result.surfaces.empty()) {
    char text[160];
    std::snprintf(text, sizeof text, "nonplanar: no upward facet within nonplanar_max_angle_deg = %.1f; sliced planar",
                  c.nonplanar_max_angle_deg);
    result.notes.push_back(text);
  } else if (printed == 0) {
    const bool only_flat = std::all_of(result.surfaces.begin(), result.surfaces.end(), [](const NonplanarSurface& s) {
      return s.reason.rfind("flat", 0) == 0;
    });
    result.notes.push_back(only_flat ? "nonplanar: the part's upward surfaces are flat, which planar layers print exactly"
                                     : "nonplanar: every candidate surface was rejected (see the report); sliced planar");
  }
  restore_support_off_kept(support, result.surfaces, head ? head->reach_cells() * head->cell_mm() : 0.0);
  RoomPlan room = make_room(mesh, result.layers, result.slices, result.surfaces, c.top_solid_layers, c.layer_height_mm,
                            c.resolution_mm);
  // A lower shell the head cannot print where the top shell above it can: left out there.
  for (const ShellHole& hole : reach.shell_holes) {
    for (NonplanarShell& shell : room.shells) {
      if (shell.surface_id == hole.surface_id && shell.shell == hole.shell) shell.area = diff_ex(shell.area, hole.area);
    }
  }
  return room;
}

// Z contouring of the top layers and the nozzle's lift on slopes (issue 15). The head that
// judged the nonplanar shells judges the contoured points too (slicing planar, the same head
// made for them alone).
void finish_tops(const PrintConfig& c, const TriangleMesh& mesh, const HeadUnderside* head, SliceResult& result) {
  if (c.z_contouring) {
    ZContouringOptions options;
    options.min_z_mm = c.z_contouring_min_z_mm;
    options.top_solid_infill = c.z_contouring_top_solid_infill;
    options.external_perimeter = c.z_contouring_external_perimeter;
    options.gap_fill = c.z_contouring_gap_fill;
    options.perimeter = c.z_contouring_perimeter;
    options.solid_infill = c.z_contouring_solid_infill;
    const ZContouringReport report =
        contour_top_paths(mesh, result.layers, result.slices, head, options, result.toolpaths);
    if (report.points_blocked > 0) {
      result.notes.push_back("z_contouring: " + std::to_string(report.points_blocked) + " of " +
                             std::to_string(report.points_moved + report.points_blocked) +
                             " points stay planar where the printhead would hit what was printed before");
    }
  }
  if (c.nozzle_slope_compensation) {
    const double tip = c.nozzle_tip_diameter_mm > 0.0 ? c.nozzle_tip_diameter_mm : 2.0 * c.nozzle_diameter_mm;
    compensate_nozzle_slope(result.toolpaths, tip);
  }
}

}  // namespace

BedFit check_bed_fit(const BoundingBox3& b, const PrintConfig& config) {
  const double tolerance = 1e-6;
  char text[400];
  if (b.min.x() < -tolerance || b.min.y() < -tolerance || b.max.x() > config.bed_size_mm[0] + tolerance ||
      b.max.y() > config.bed_size_mm[1] + tolerance) {
    std::snprintf(text, sizeof text, "spans x %.2f..%.2f mm, y %.2f..%.2f mm, outside the bed (bed_size_mm = %.0f x %.0f)",
                  b.min.x(), b.max.x(), b.min.y(), b.max.y(), config.bed_size_mm[0], config.bed_size_mm[1]);
    return {true, text};
  }
  if (b.max.z() > config.max_print_height_mm + tolerance) {
    std::snprintf(text, sizeof text, "is %.2f mm tall, above max_print_height_mm = %.1f", b.max.z(),
                  config.max_print_height_mm);
    return {false, text};
  }
  return {};
}

void place_part(TriangleMesh& mesh, const PrintConfig& config) {
  place_mesh(mesh, placement_of(config), Vec2(config.bed_size_mm[0], config.bed_size_mm[1]));
}

std::string default_package_dir() {
  if (const char* dir = std::getenv("NPS_SHARE_DIR")) return dir;
  return NPS_PACKAGE_DIR;
}

std::string printhead_urdf_path(const PrintConfig& config, const std::string& package_dir) {
  const std::string& urdf = config.printhead_urdf;
  return !urdf.empty() && urdf[0] == '/' ? urdf : package_dir + "/" + urdf;
}

Slicer::Slicer(PrintConfig config, const std::string& package_dir) : config_(std::move(config)) {
  validate(config_);
  if ((config_.nonplanar_layers || config_.z_contouring) && config_.collision_model != CollisionModel::Cone) {
    printer_ = std::make_shared<PrinterModel>(
        PrinterModel::from_urdf_file(printhead_urdf_path(config_, package_dir), package_dir));
  }
}

void Slicer::use_printer(std::shared_ptr<const PrinterModel> printer) {
  if (printer_ && printer) printer_ = std::move(printer);
}

SliceResult Slicer::plan(TriangleMesh mesh, const ProgressCallback& caller_progress) const {
  const auto started = std::chrono::steady_clock::now();
  const Deadline deadline(config_.max_slicing_time_s);
  // Every progress report is also a look at the clock.
  const ProgressCallback progress = [&](const Progress& p) {
    deadline.check(p.stage);
    return !caller_progress || caller_progress(p);
  };
  report_progress(progress, {"place", 0.05, -1});
  place_part(mesh, config_);
  SliceResult result = plan_once(mesh, progress, deadline);
  const bool any_printed = std::any_of(result.surfaces.begin(), result.surfaces.end(), [](const NonplanarSurface& s) {
    return s.verdict != SurfaceVerdict::Rejected;
  });
  // The reachability check already kept only what the URDF head clears. The review in FCL
  // against an OctoMap of the toolpaths runs when its printed volume is wanted (markers, a
  // saved .bt) and reports what it finds; it cuts nothing.
  if (printer_ && any_printed && (volume_cube_mm_ > 0.0 || !save_volume_bt_.empty())) {
    report_progress(progress, {"head review", 0.85, -1});
    HeadCheckOptions options = head_check_options(config_);
    options.save_volume_bt = save_volume_bt_;
    options.volume_cube_mm = volume_cube_mm_;
    // The G-code's travels differ from the review's model of them: they rise over the whole
    // head (generate_gcode), which the G-code replay of the tests judges.
    options.check_travel = false;
    result.head_collisions = check_head_collisions(result.toolpaths, *printer_, options, &result.printed_volume);
    if (!result.head_collisions.empty())
      result.notes.push_back("printhead: the FCL review finds " + describe(result.head_collisions.front()));
  }
  for (NonplanarSurface& s : result.surfaces) s.facets = {};
  result.slicing_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

SliceResult Slicer::plan_once(const TriangleMesh& mesh, const ProgressCallback& progress,
                              const Deadline& deadline) const {
  SliceResult result;
  const PrintConfig& c = config_;
  result.part_bounds = mesh.bounds();
  check_fits_bed(result.part_bounds, c);

  report_progress(progress, {"slice", 0.1, -1});
  result.layers = plan_layers(result.part_bounds.max.z(), c.first_layer_height_mm, c.layer_height_mm);
  // Checked before slicing, which allocates per layer.
  if (static_cast<long>(result.layers.size()) > c.max_layers) {
    throw InputError("the part needs " + std::to_string(result.layers.size()) + " layers (" +
                     format_mm(result.part_bounds.max.z()) + " tall at layer_height_mm = " + format_mm(c.layer_height_mm) +
                     "), over the limit max_layers = " + std::to_string(c.max_layers) +
                     "; use thicker layers or raise the option max_layers");
  }
  // The head's underside needs only the part's size: it is made while the part is sliced.
  // Slicing planar, Z contouring asks a head of its own: result.head would change the travels.
  tbb::task_group head_making;
  std::shared_ptr<const HeadUnderside> contour_head;
  if (c.nonplanar_layers || c.z_contouring)
    head_making.run([&] {
      (c.nonplanar_layers ? result.head : contour_head) = make_head_underside(c, printer_.get(), result.part_bounds);
    });
  std::vector<double> planes;
  for (const Layer& layer : result.layers) planes.push_back(layer.slice_z_mm);
  result.slices = slice_mesh(mesh, planes, &result.slice_report, progress);
  const std::size_t n = result.layers.size();
  // Fine meshes give contours with a point every few micrometres; everything after slicing
  // runs on polygons, so drop the points within the resolution first (as Slic3r does).
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    result.slices[i] = simplify_ex(result.slices[i], scaled(c.resolution_mm));
  });
  check_something_to_print(result, c);

  report_progress(progress, {"support", 0.25, -1});
  PartSupport support = plan_part_support(c, mesh, result.layers, result.slices);
  result.overhangs = support.summary;

  const Point seam_reference = scaled_point(result.part_bounds.max.x(), result.part_bounds.max.y() + 1000.0);
  const ToolpathOptions options = toolpath_options(c, seam_reference);
  std::vector<std::vector<IslandPerimeters>> perimeters(n);
  std::vector<ExPolygons> fill_areas(n);
  std::vector<char> has_perimeters(n, 0);
  const auto make_perimeters = [&](std::size_t i) {
    deadline.check("perimeters");
    perimeters[i] = generate_perimeters(result.slices[i], perimeter_options(options, result.layers[i]));
    for (const IslandPerimeters& island : perimeters[i]) {
      fill_areas[i].insert(fill_areas[i].end(), island.fill_area.begin(), island.fill_area.end());
    }
    has_perimeters[i] = 1;
  };

  report_progress(progress, {"nonplanar", 0.3, -1});
  head_making.wait();
  // The layers no stack can change get their perimeters while the reachability walk runs.
  const RoomPlan room = plan_nonplanar(c, mesh, result.head.get(), result, support, [&](const std::vector<char>& untouched) {
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
      if (untouched[i]) make_perimeters(i);
    });
  });

  report_progress(progress, {"perimeters", 0.4, -1});
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    if (!has_perimeters[i]) make_perimeters(i);
  });

  report_progress(progress, {"classify", 0.55, -1});
  ClassifyOptions classify;
  classify.top_solid_layers = c.top_solid_layers;
  classify.bottom_solid_layers = c.bottom_solid_layers;
  classify.sparse_infill = c.infill_density_percent > 0.0;
  const std::vector<LayerSurfaces> surfaces = classify_surfaces(result.slices, fill_areas, classify, room.covered);

  report_progress(progress, {"fill", 0.65, -1});
  std::vector<std::vector<IslandPaths>> island_paths(n);
  // Topmost ironing runs only where nothing of the part lies above.
  const std::vector<ExPolygons> open_above =
      c.ironing == IroningType::Topmost ? areas_open_above(result.slices) : std::vector<ExPolygons>();
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    deadline.check("fill");
    island_paths[i] = build_island_paths(result.layers[i], perimeters[i], surfaces[i], options,
                                         open_above.empty() ? nullptr : &open_above[i], &support.overhangs[i]);
  });

  report_progress(progress, {"order", 0.8, -1});
  std::map<int, std::unique_ptr<SurfaceHeightField>> height_fields;
  for (const NonplanarSurface& s : result.surfaces) {
    if (s.verdict != SurfaceVerdict::Rejected) height_fields[s.id] = std::make_unique<SurfaceHeightField>(mesh, s.facets);
  }
  std::vector<std::vector<std::size_t>> shells_by_layer(n);  // indices into room.shells
  for (std::size_t k = 0; k < room.shells.size(); ++k)
    shells_by_layer[static_cast<std::size_t>(room.shells[k].layer_index)].push_back(k);
  for (auto& shells : shells_by_layer) {
    std::stable_sort(shells.begin(), shells.end(),
                     [&](std::size_t a, std::size_t b) { return room.shells[a].shell > room.shells[b].shell; });
  }
  // The shells' paths do not depend on the order of the print: planned side by side first.
  std::vector<ShellPlan> shell_plans(room.shells.size());
  tbb::parallel_for(std::size_t(0), room.shells.size(),
                    [&](std::size_t k) { shell_plans[k] = plan_shell(room.shells[k], options); });
  Point position(0, 0);
  result.toolpaths.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    deadline.check("order");
    std::vector<PlanarPath> adhesion;
    if (static_cast<int>(i) < c.skirt_height_layers || (i == 0 && c.brim_width_mm > 0.0)) {
      adhesion = first_layer_adhesion(c, result.slices[0], layer_extrusion_width_mm(options, result.layers[i]));
      if (i > 0) {  // the brim is a first-layer thing; the skirt may go higher
        adhesion.erase(std::remove_if(adhesion.begin(), adhesion.end(),
                                      [](const PlanarPath& p) { return p.role == ExtrusionRole::Brim; }),
                       adhesion.end());
      }
    }
    // Support goes first, with the skirt: the part's walls over it then find it in place.
    for (PlanarPath& path : support_paths_of_layer(support, result.layers[i], c)) adhesion.push_back(std::move(path));
    result.toolpaths.push_back(order_layer(result.layers[i], std::move(adhesion),
                                           std::move(island_paths[i]), options, position));
    // The nonplanar shells homed here, deepest first, after the planar paths of the layer.
    for (const std::size_t k : shells_by_layer[i]) {
      const NonplanarShell& shell = room.shells[k];
      std::vector<ExtrusionPath> paths =
          shell_toolpaths(shell, std::move(shell_plans[k]), *height_fields.at(shell.surface_id), position);
      auto& layer_paths = result.toolpaths.back().paths;
      layer_paths.insert(layer_paths.end(), std::make_move_iterator(paths.begin()), std::make_move_iterator(paths.end()));
    }
    // Support standing on a surface homed here, now that its shells are printed: the one
    // exception to the layer order besides the shells themselves (docs/print_order.md).
    for (const DeferredSupport& deferred : support.deferred) {
      if (deferred.home_layer != static_cast<int>(i)) continue;
      const SurfaceHeightField& surface = *height_fields.at(deferred.surface_id);
      for (LayerToolpaths& layer : deferred_support_toolpaths(deferred, result.layers, surface, c, position))
        result.toolpaths.push_back(std::move(layer));
    }
  }
  // Deferred support adds layers: the index is the print position (unique, as a sequential print
  // keeps it), which markers and collision reports name.
  if (!support.deferred.empty()) {
    for (std::size_t k = 0; k < result.toolpaths.size(); ++k) result.toolpaths[k].index = static_cast<int>(k);
  }
  const std::string support_text = support_note(support, result.layers, c);
  if (!support_text.empty()) result.notes.push_back(support_text);

  if (c.z_contouring || c.nozzle_slope_compensation) report_progress(progress, {"top finish", 0.82, -1});
  finish_tops(c, mesh, c.nonplanar_layers ? result.head.get() : contour_head.get(), result);

  // Contours too small for one line leave only the skirt: as empty a print as no contour at all.
  const bool prints_part = std::any_of(result.toolpaths.begin(), result.toolpaths.end(), [](const LayerToolpaths& l) {
    return std::any_of(l.paths.begin(), l.paths.end(), [](const ExtrusionPath& p) {
      return p.role != ExtrusionRole::Skirt && p.role != ExtrusionRole::Brim;
    });
  });
  if (!prints_part) {
    throw InputError("nothing to print: the part's cross-sections are too small for a single line of extrusion_width_mm = " +
                     format_mm(c.extrusion_width_mm) + " on all " + std::to_string(n) + " layer(s); scale the part up");
  }
  if (result.slice_report.open_chains_closed > 0) {
    result.notes.push_back("closed " + std::to_string(result.slice_report.open_chains_closed) +
                           " open contour(s) left by holes in the mesh");
  }
  if (result.slice_report.open_chains_dropped > 0) {
    result.notes.push_back("dropped " + std::to_string(result.slice_report.open_chains_dropped) +
                           " contour piece(s) that could not be closed (mesh has holes)");
  }
  return result;
}

void Slicer::write_gcode(SliceResult& result, std::ostream& out, const ProgressCallback& progress) const {
  // The budget of max_slicing_time_s left after planning.
  const Deadline deadline(config_.max_slicing_time_s - result.slicing_time_s);
  deadline.check("gcode");
  report_progress(progress, {"gcode", 0.9, -1});
  // The generator counts 0..1 over its layers; that is the last tenth of the whole job.
  const ProgressCallback scaled_progress = [&progress, &deadline](const Progress& p) {
    deadline.check(p.stage);
    return !progress || progress({p.stage, 0.9 + 0.1 * p.fraction, p.layer});
  };
  result.gcode = generate_gcode(result.toolpaths, config_, out, scaled_progress, result.head.get());
}

void Slicer::write_gcode(SliceResult& result, const std::string& gcode_path,
                         const ProgressCallback& progress) const {
  const auto started = std::chrono::steady_clock::now();
  const std::string partial = gcode_path + ".part";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(gcode_path + ": cannot write the G-code file there (check the folder exists and is writable)");
    try {
      write_gcode(result, out, progress);
      out.close();
      if (!out) throw InputError(gcode_path + ": writing the G-code failed (disk full?)");
    } catch (...) {
      out.close();
      std::remove(partial.c_str());
      throw;
    }
  }
  if (std::rename(partial.c_str(), gcode_path.c_str()) != 0) {
    std::remove(partial.c_str());
    throw InputError(gcode_path + ": cannot move the finished G-code into place");
  }
  result.slicing_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

SliceResult slice_file(const std::string& mesh_path, const PrintConfig& config,
                       const std::string& gcode_path, const ProgressCallback& progress,
                       const std::string& package_dir, const std::string& volume_bt_path) {
  Slicer slicer(config, package_dir);
  if (!volume_bt_path.empty()) slicer.save_printed_volume(volume_bt_path);
  return slice_file(mesh_path, slicer, gcode_path, progress);
}

SliceResult slice_file(const std::string& mesh_path, const Slicer& slicer, const std::string& gcode_path,
                       const ProgressCallback& progress) {
  const auto started = std::chrono::steady_clock::now();
  const PrintConfig& config = slicer.config();
  report_progress(progress, {"read", 0.0, -1});
  MeshLimits limits;
  limits.max_facets = config.max_facets;
  limits.max_file_size_mb = config.max_file_size_mb;
  MeshReport mesh_report;
  TriangleMesh mesh = load_mesh(mesh_path, &mesh_report, limits);
  SliceResult result;
  try {
    result = slicer.plan(std::move(mesh), progress);
  } catch (const InputError& error) {
    // The stages judge the placed part; the user knows it by its file.
    throw InputError("mesh file '" + mesh_path + "': " + error.what());
  }
  result.mesh_report = mesh_report;
  for (const std::string& repair : mesh_report.repairs) result.notes.insert(result.notes.begin(), "mesh: " + repair);
  slicer.write_gcode(result, gcode_path, progress);
  result.slicing_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  report_progress(progress, {"done", 1.0, -1});
  return result;
}

}  // namespace nps
