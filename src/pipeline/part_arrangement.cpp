// Arranging several parts on the bed, refusing overlaps, and slicing them as one placed mesh.
#include "nonplanar_slicer/pipeline/part_arrangement.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "nonplanar_slicer/pipeline/sequential_print.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"
#include "nonplanar_slicer/slicing/slice_mesh.hpp"

namespace nps {
namespace {

constexpr double kToleranceMm = 1e-6;
// Cross-sections that share less than this are touching, not overlapping.
constexpr double kOverlapAreaMm2 = 0.01;

std::string quoted(const JobPart& part) { return "'" + part.name + "'"; }

void check_on_bed(const JobPart& part, const BoundingBox3& b, const PrintConfig& config) {
  const BedFit fit = check_bed_fit(b, config);
  if (fit.problem.empty()) return;
  throw InputError("part " + quoted(part) + " " + fit.problem +
                   (fit.off_bed ? "; move it (translation_mm, or a pose) or let it be arranged (center_on_bed: true)" : ""));
}

// Moves the parts in 'order' into rows across the bed, 'gaps' apart (x within a row, y between
// rows), and centres the group. 'why' says where the gaps come from, for the refusal.
void arrange_in_rows(std::vector<JobPart>& parts, const std::vector<std::size_t>& order, const PrintConfig& config,
                     const SequentialGaps& gaps, const std::string& why) {
  const double bed_x = config.bed_size_mm[0], bed_y = config.bed_size_mm[1];
  std::vector<Vec2> corner(parts.size(), Vec2::Zero());  // where each part's box minimum goes
  double x = 0.0, y = 0.0, row_depth = 0.0, group_x = 0.0;
  for (std::size_t i : order) {
    const Vec3 size = parts[i].mesh.bounds().size();
    if (x > 0.0 && x + size.x() > bed_x) {  // next row
      y += row_depth + gaps.y_mm;
      x = 0.0;
      row_depth = 0.0;
    }
    corner[i] = Vec2(x, y);
    group_x = std::max(group_x, x + size.x());
    row_depth = std::max(row_depth, size.y());
    x += size.x() + gaps.x_mm;
  }
  const double group_y = y + row_depth;
  if (group_x > bed_x + kToleranceMm || group_y > bed_y + kToleranceMm) {
    char text[400];
    std::snprintf(text, sizeof text,
                  "the %zu parts to arrange need %.1f x %.1f mm with %s, more than the bed "
                  "(bed_size_mm = %.0f x %.0f); print fewer parts or scale them down",
                  order.size(), group_x, group_y, why.c_str(), bed_x, bed_y);
    throw InputError(text);
  }
  const Vec2 origin(0.5 * (bed_x - group_x), 0.5 * (bed_y - group_y));
  for (std::size_t i : order) {
    const BoundingBox3 b = parts[i].mesh.bounds();
    const Vec3 shift(origin.x() + corner[i].x() - b.min.x(), origin.y() + corner[i].y() - b.min.y(), 0.0);
    for (Vec3& v : parts[i].mesh.vertices) v += shift;
  }
}

bool boxes_overlap_xy(const BoundingBox3& a, const BoundingBox3& b) {
  return a.min.x() < b.max.x() && b.min.x() < a.max.x() && a.min.y() < b.max.y() && b.min.y() < a.max.y();
}

// Refuses two parts whose cross-sections share area at any layer's slice plane.
void check_no_overlap(const std::vector<JobPart>& parts, const std::vector<BoundingBox3>& bounds,
                      const PrintConfig& config) {
  double top = 0.0;
  for (const BoundingBox3& b : bounds) top = std::max(top, b.max.z());
  std::vector<double> planes;
  for (const Layer& layer : plan_layers(top, config.first_layer_height_mm, config.layer_height_mm)) {
    planes.push_back(layer.slice_z_mm);
  }
  std::vector<std::vector<ExPolygons>> slices(parts.size());
  auto slices_of = [&](std::size_t i) -> const std::vector<ExPolygons>& {
    if (slices[i].empty()) slices[i] = slice_mesh(parts[i].mesh, planes, nullptr, {});
    return slices[i];
  };
  for (std::size_t a = 0; a < parts.size(); ++a) {
    for (std::size_t b = a + 1; b < parts.size(); ++b) {
      if (!boxes_overlap_xy(bounds[a], bounds[b])) continue;
      const std::vector<ExPolygons>& sa = slices_of(a);
      const std::vector<ExPolygons>& sb = slices_of(b);
      for (std::size_t layer = 0; layer < planes.size(); ++layer) {
        if (sa[layer].empty() || sb[layer].empty()) continue;
        const double shared = area_mm2(intersection_ex(sa[layer], sb[layer]));
        if (shared < kOverlapAreaMm2) continue;
        char text[300];
        std::snprintf(text, sizeof text,
                      " overlap: at z = %.2f mm their cross-sections share %.2f mm2; move them apart (translation_mm, "
                      "or the parts' poses) or let them be arranged (center_on_bed: true)",
                      planes[layer], shared);
        throw InputError("parts " + quoted(parts[a]) + " and " + quoted(parts[b]) + text);
      }
    }
  }
}

TriangleMesh merge_meshes(const std::vector<JobPart>& parts) {
  TriangleMesh merged;
  for (const JobPart& part : parts) {
    const int vertex_offset = static_cast<int>(merged.vertices.size());
    const int facet_offset = static_cast<int>(merged.facets.size());
    merged.vertices.insert(merged.vertices.end(), part.mesh.vertices.begin(), part.mesh.vertices.end());
    merged.facet_normals.insert(merged.facet_normals.end(), part.mesh.facet_normals.begin(), part.mesh.facet_normals.end());
    for (std::size_t f = 0; f < part.mesh.facets.size(); ++f) {
      std::array<int, 3> facet = part.mesh.facets[f];
      for (int& v : facet) v += vertex_offset;
      merged.facets.push_back(facet);
      std::array<int, 3> across = f < part.mesh.neighbours.size() ? part.mesh.neighbours[f] : std::array<int, 3>{-1, -1, -1};
      for (int& n : across) n = n < 0 ? -1 : n + facet_offset;
      merged.neighbours.push_back(across);
    }
  }
  return merged;
}

}  // namespace

Placement part_placement(const PrintConfig& config) {
  Placement p;
  p.scale = config.scale;
  p.rotation_deg = Vec3(config.rotation_deg[0], config.rotation_deg[1], config.rotation_deg[2]);
  p.translation_mm = Vec3(config.translation_mm[0], config.translation_mm[1], config.translation_mm[2]);
  p.center_on_bed = config.center_on_bed;
  return p;
}

PrintConfig config_for_arranged_mesh(PrintConfig config) {
  config.scale = 1.0;
  config.rotation_deg = {0.0, 0.0, 0.0};
  config.translation_mm = {0.0, 0.0, 0.0};
  config.center_on_bed = false;
  return config;
}

ArrangedParts arrange_parts(std::vector<JobPart> parts, const PrintConfig& config, const GapsForHeight& gaps_for) {
  if (parts.empty()) throw InputError("no part to print: the job lists no mesh");
  const Vec2 bed(config.bed_size_mm[0], config.bed_size_mm[1]);
  std::vector<std::size_t> arranged;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    try {
      place_mesh(parts[i].mesh, parts[i].placement, bed);
    } catch (const InputError& error) {
      throw InputError("part " + quoted(parts[i]) + ": " + error.what());
    }
    if (parts[i].placement.center_on_bed) arranged.push_back(i);
  }
  // One part centred on the bed stays exactly where the single-part path puts it.
  if (arranged.size() > 1) {
    SequentialGaps gaps{config.part_spacing_mm, config.part_spacing_mm};
    char why[200];
    std::snprintf(why, sizeof why, "part_spacing_mm = %.1f", config.part_spacing_mm);
    if (gaps_for) {
      double earlier = 0.0;  // the tallest part printed before the last
      for (std::size_t k = 0; k + 1 < parts.size(); ++k) earlier = std::max(earlier, parts[k].mesh.bounds().size().z());
      gaps = gaps_for(earlier);
      std::snprintf(why, sizeof why,
                    "the room the printhead needs beside parts %.1f mm tall printed before (%.1f mm in x, %.1f mm in y)",
                    earlier, gaps.x_mm, gaps.y_mm);
    }
    arrange_in_rows(parts, arranged, config, gaps, why);
  }
  ArrangedParts result;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    result.bounds.push_back(parts[i].mesh.bounds());
    check_on_bed(parts[i], result.bounds.back(), config);
  }
  check_no_overlap(parts, result.bounds, config);
  result.mesh = merge_meshes(parts);
  for (JobPart& part : parts) {
    result.names.push_back(part.name);
    result.placed.push_back(std::move(part.mesh));
  }
  return result;
}

SliceResult slice_parts(std::vector<JobPart> parts, const PrintConfig& config, const Slicer& slicer,
                        const std::string& gcode_path, const ProgressCallback& progress) {
  const auto started = std::chrono::steady_clock::now();
  MeshReport merged_report;
  std::vector<std::string> notes;
  for (const JobPart& part : parts) {
    merged_report.input_facets += part.mesh_report.input_facets;
    merged_report.vertices += part.mesh_report.vertices;
    merged_report.open_edges += part.mesh_report.open_edges;
    merged_report.non_manifold_edges += part.mesh_report.non_manifold_edges;
    merged_report.flipped_facets += part.mesh_report.flipped_facets;
    merged_report.flipped_facets_repaired += part.mesh_report.flipped_facets_repaired;
    for (const std::string& repair : part.mesh_report.repairs) notes.push_back("mesh '" + part.name + "': " + repair);
  }
  const std::size_t count = parts.size();
  report_progress(progress, {"place", 0.04, -1});
  std::shared_ptr<const PrinterModel> printer;
  const bool sequential = config.sequential_printing && count > 1;
  if (sequential) {
    printer = slicer.printer();
    if (!printer) {
      if (config.printhead_urdf.empty()) {
        throw InputError("sequential_printing needs the printer's URDF to judge the gantry, but printhead_urdf is "
                         "empty; name one (e.g. urdf/ultimaker2.urdf) or set sequential_printing: false");
      }
      const std::string package_dir = default_package_dir();
      printer = std::make_shared<PrinterModel>(
          PrinterModel::from_urdf_file(printhead_urdf_path(config, package_dir), package_dir));
    }
  }
  // Printed one after the other, arranged parts keep the head's room apart (PrusaSlicer arranges
  // by its extruder clearance); printed together, part_spacing_mm.
  GapsForHeight gaps_for;
  if (sequential) gaps_for = [&](double earlier) { return sequential_gaps(*printer, config, earlier); };
  ArrangedParts arranged = arrange_parts(std::move(parts), config, gaps_for);
  SliceResult result;
  if (sequential) {
    result = plan_sequential(arranged.placed, arranged.names, slicer, *printer, progress);
    notes.push_back(std::to_string(count) + " parts printed one after the other; the printer's URDF head and gantry "
                    "clear the parts printed before");
  } else {
    result = slicer.plan(std::move(arranged.mesh), progress);
    notes.push_back(std::to_string(count) + " parts printed together, layer by layer");
  }
  result.mesh_report = merged_report;
  result.notes.insert(result.notes.begin(), notes.begin(), notes.end());
  slicer.write_gcode(result, gcode_path, progress);
  result.slicing_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  report_progress(progress, {"done", 1.0, -1});
  return result;
}

SliceResult slice_files(const std::vector<std::string>& mesh_paths, const std::vector<Placement>& placements,
                        const PrintConfig& config, const std::string& gcode_path, const ProgressCallback& progress,
                        const std::string& package_dir, const std::string& volume_bt_path) {
  Slicer slicer(config_for_arranged_mesh(config), package_dir);
  if (!volume_bt_path.empty()) slicer.save_printed_volume(volume_bt_path);
  MeshLimits limits;
  limits.max_facets = config.max_facets;
  limits.max_file_size_mb = config.max_file_size_mb;
  std::vector<JobPart> parts;
  report_progress(progress, {"read", 0.0, -1});
  for (std::size_t i = 0; i < mesh_paths.size(); ++i) {
    JobPart part;
    part.name = mesh_paths[i];
    part.mesh = load_mesh(mesh_paths[i], &part.mesh_report, limits);
    part.placement = i < placements.size() ? placements[i] : part_placement(config);
    parts.push_back(std::move(part));
  }
  return slice_parts(std::move(parts), config, slicer, gcode_path, progress);
}

}  // namespace nps
