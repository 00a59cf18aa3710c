// nps_slice: the command-line slicer (mesh in, G-code out, summary on the terminal); no ROS.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/pipeline/head_review.hpp"
#include "nonplanar_slicer/pipeline/part_arrangement.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"

namespace {

const char* kUsage =
    "usage: nps_slice MODEL [--set placement=... ...] [MODEL ...] -o OUT.gcode [--profile NAME|FILE]\n"
    "                 [--set key=value ...] [--quiet]\n"
    "       nps_slice --list-options\n"
    "\n"
    "Slices MODEL (STL, OBJ, PLY, 3MF) to Marlin G-code; several models print together, layer by layer.\n"
    "A placement option (scale, rotation_deg, translation_mm, center_on_bed) set after a MODEL applies\n"
    "to that model alone; parts left centred on the bed are arranged in rows part_spacing_mm apart.\n"
    "  -o, --output FILE     where the G-code goes (written only when slicing succeeds)\n"
    "  -p, --profile NAME    a printer profile under config/printers/ (default generic_marlin)\n"
    "                        or a path to a YAML profile\n"
    "  -s, --set KEY=VALUE   override one option (repeatable), e.g. --set layer_height_mm=0.3\n"
    "  -q, --quiet           no progress display\n"
    "      --timings         print the wall time of each stage\n"
    "      --save-volume F   write the printed volume of the head check as an OctoMap (.bt)\n"
    "      --list-options    every option with its type and allowed range\n";


std::string format_duration(double seconds) {
  const long s = std::lround(seconds);
  char text[64];
  if (s >= 3600) std::snprintf(text, sizeof text, "%ldh %02ldm %02lds", s / 3600, s / 60 % 60, s % 60);
  else std::snprintf(text, sizeof text, "%ldm %02lds", s / 60, s % 60);
  return text;
}

using Settings = std::vector<std::pair<std::string, std::string>>;

bool is_placement_key(const std::string& key) {
  return key == "scale" || key == "rotation_deg" || key == "translation_mm" || key == "center_on_bed";
}

struct Model {
  std::string path;
  Settings placement;  // placement options given after it
};

struct Arguments {
  std::vector<Model> models;
  std::string output, profile = "generic_marlin";
  Settings sets;
  bool quiet = false;
  bool timings = false;
  std::string volume_bt;
};

// Returns false (after printing why) when the command line is unusable.
bool parse_arguments(int argc, char** argv, Arguments& args) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(name) + " needs a value");
      return argv[++i];
    };
    if (a == "-o" || a == "--output") args.output = value("--output");
    else if (a == "-p" || a == "--profile") args.profile = value("--profile");
    else if (a == "-s" || a == "--set") {
      const std::string kv = value("--set");
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--set wants KEY=VALUE, got '" + kv + "'");
      const std::string key = kv.substr(0, eq);
      if (is_placement_key(key) && !args.models.empty()) {
        args.models.back().placement.emplace_back(key, kv.substr(eq + 1));
      } else {
        args.sets.emplace_back(key, kv.substr(eq + 1));
      }
    } else if (a == "-q" || a == "--quiet") args.quiet = true;
    else if (a == "--timings") args.timings = true;
    else if (a == "--save-volume") args.volume_bt = value("--save-volume");
    else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option '" + a + "'");
    else args.models.push_back({a, {}});
  }
  if (args.models.empty()) throw std::invalid_argument("no model given");
  if (args.output.empty()) throw std::invalid_argument("no output given (-o OUT.gcode)");
  return true;
}

void print_summary(const nps::SliceResult& r, const std::string& output) {
  const nps::MeshReport& m = r.mesh_report;
  std::printf("mesh:           %zu facets, %zu vertices, %s, %s\n", m.input_facets, m.vertices,
              m.watertight() ? "watertight" : "NOT watertight",
              m.consistently_oriented() ? "consistently oriented" : "inconsistent orientation");
  if (!m.watertight()) {
    std::printf("                %zu open edges, %zu non-manifold edges\n", m.open_edges, m.non_manifold_edges);
  }
  for (const std::string& note : r.notes) std::printf("note:           %s\n", note.c_str());
  // Specks (below the minimum area) are counted, not listed: a wavy part has hundreds.
  int specks = 0;
  for (const nps::NonplanarSurface& s : r.surfaces) {
    if (s.verdict == nps::SurfaceVerdict::Rejected && s.reason.rfind("too small", 0) == 0) {
      ++specks;
      continue;
    }
    std::printf("nonplanar %3d:  %8.1f mm2, z %.2f..%.2f mm, max slope %4.1f deg: %s", s.id, s.area_mm2, s.z_min_mm,
                s.z_max_mm, s.max_slope_deg, nps::verdict_name(s.verdict));
    if (s.verdict == nps::SurfaceVerdict::Clipped) std::printf(" (%.1f mm2 kept)", s.kept_area_mm2);
    std::printf("%s%s\n", s.reason.empty() ? "" : ": ", s.reason.c_str());
  }
  // The first few collisions say enough; a hopeless surface has hundreds.
  constexpr std::size_t kListed = 5;
  for (std::size_t i = 0; i < r.head_collisions.size() && i < kListed; ++i) {
    const nps::HeadCollision& c = r.head_collisions[i];
    std::printf("printhead:      surface %d: %s\n", c.surface_id, nps::describe(c).c_str());
  }
  if (r.head_collisions.size() > kListed) {
    std::printf("printhead:      %zu more collision(s)\n", r.head_collisions.size() - kListed);
  }
  if (specks > 0) std::printf("nonplanar:      %d more candidate(s) rejected as too small (nonplanar_min_area_mm2)\n", specks);
  const nps::Vec3 size = r.part_bounds.size();
  std::printf("part:           %.2f x %.2f x %.2f mm\n", size.x(), size.y(), size.z());
  std::printf("layers:         %zu\n", r.layers.size());
  std::printf("estimated time: %s (%.0f s)\n", format_duration(r.gcode.estimated_time_s).c_str(), r.gcode.estimated_time_s);
  std::printf("filament:       %.3f m (%.2f cm3)\n", r.gcode.filament_mm / 1000.0, r.gcode.filament_volume_mm3 / 1000.0);
  std::printf("slicing time:   %.3f s\n", r.slicing_time_s);
  std::printf("G-code:         %s (%zu lines)\n", output.c_str(), r.gcode.line_count);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (!std::strcmp(argv[i], "--list-options")) {
      for (const nps::OptionInfo& o : nps::list_options()) {
        std::printf("%-36s %-9s %s\n", o.key.c_str(), o.type.c_str(), o.range.c_str());
      }
      return 0;
    }
  }
  Arguments args;
  try {
    parse_arguments(argc, argv, args);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "nps_slice: %s\n\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    nps::PrintConfig config =
        nps::load_profile(nps::resolve_profile_path(args.profile, nps::default_package_dir() + "/config/printers"));
    for (const auto& [key, value] : args.sets) nps::set_option(config, key, value);
    const bool show_progress = !args.quiet && isatty(STDERR_FILENO);
    // Stage timings: the time from each stage's first report to the next stage's.
    std::vector<std::pair<std::string, std::chrono::steady_clock::time_point>> stages;
    nps::ProgressCallback progress = [&](const nps::Progress& p) {
      if (args.timings && (stages.empty() || stages.back().first != p.stage)) {
        stages.emplace_back(p.stage, std::chrono::steady_clock::now());
      }
      if (show_progress) {
        const int width = 30, filled = static_cast<int>(p.fraction * width + 0.5);
        std::fprintf(stderr, "\r[%-*.*s] %3.0f%% %-12s", width, filled, "##############################",
                     100.0 * p.fraction, p.stage.c_str());
        std::fflush(stderr);
      }
      return true;
    };
    nps::SliceResult result;
    if (args.models.size() == 1) {
      for (const auto& [key, value] : args.models[0].placement) nps::set_option(config, key, value);
      result = nps::slice_file(args.models[0].path, config, args.output, progress, nps::default_package_dir(), args.volume_bt);
    } else {
      std::vector<std::string> paths;
      std::vector<nps::Placement> placements;
      for (const Model& model : args.models) {
        nps::PrintConfig own = config;
        for (const auto& [key, value] : model.placement) nps::set_option(own, key, value);
        paths.push_back(model.path);
        placements.push_back(nps::part_placement(own));
      }
      result = nps::slice_files(paths, placements, config, args.output, progress, nps::default_package_dir(),
                                args.volume_bt);
    }
    if (show_progress) std::fputs("\r\033[K", stderr);
    print_summary(result, args.output);
    for (std::size_t i = 0; i + 1 < stages.size(); ++i) {
      const double seconds = std::chrono::duration<double>(stages[i + 1].second - stages[i].second).count();
      std::printf("stage %-10s %.3f s\n", stages[i].first.c_str(), seconds);
    }
    return 0;
  } catch (const nps::InputError& e) {
    std::fprintf(stderr, "\nnps_slice: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nnps_slice: internal error: %s\n", e.what());
    return 3;
  }
}
