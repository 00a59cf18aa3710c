// The independent checker from the shell: judge a sliced part's G-code, or write the generated parts as STL.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "checker/bead_support.hpp"
#include "checker/part_judgement.hpp"
#include "checker/print_order.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "support/generated_parts.hpp"

namespace {

const char* kUsage =
    "usage: nps_check judge MODEL GCODE [--profile NAME|FILE] [--set key=value ...] [--no-reach] [--collisions N]\n"
    "         replays GCODE (sliced from MODEL with that profile and those options) and prints one line\n"
    "         'collisions=.. reachable_mm2=.. kept_mm2=.. (of the reachable) kept_unreachable_mm2=.. ratio=..\n"
    "         path_error_mean_mm=.. (top shell nozzle path against the model top) ...'\n"
    "         then the collisions (up to N, default 5; each names what of the head it hit, 'cone' or\n"
    "         a link of the profile's printhead_urdf) and the candidate surfaces\n"
    "       nps_check replay GCODE [--profile NAME|FILE] [--set key=value ...] [--violations N]\n"
    "         replays GCODE alone (any slicer's) and prints one line 'order_violations=.. deepest_mm=..\n"
    "         walls_on_air_pct=.. wall_samples=.. extruded_mm3=.. part_mm3=.. support_mm3=..': moves through\n"
    "         material printed before them under the profile's head, wall length with nothing under it, all\n"
    "         filament, that of the part alone (no skirt, brim or support), the support beads' volume;\n"
    "         then up to N violations (default 3)\n"
    "       nps_check parts OUT_DIR [COUNT]\n"
    "         writes generated parts seed 1..COUNT (default 50) and the hand-made cases as binary STL\n";

std::string file_name(const std::string& name) {
  std::string out;
  for (char c : name) {
    const bool word = std::isalnum(static_cast<unsigned char>(c));
    if (word)
      out += c;
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  return out;
}

int write_parts(const std::string& folder, int count) {
  std::filesystem::create_directories(folder);
  std::vector<nps::models::GeneratedPart> parts = nps::models::make_hand_made_cases();
  for (auto& p : nps::models::make_generated_parts(count)) parts.push_back(std::move(p));
  for (const auto& p : parts) {
    const std::string path = (std::filesystem::path(folder) / (file_name(p.name) + ".stl")).string();
    nps::write_stl(p.mesh, path);
    std::printf("%s: %zu facets: %s\n", path.c_str(), p.mesh.facet_count(), p.description.c_str());
  }
  return 0;
}

// A PPM from above (+y up): grey model, blue unreachable and yellow reachable candidate points
// left planar, green kept, magenta kept but unreachable, red collision tips.
void write_picture(const nps::check::Judgement& j, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::invalid_argument("cannot write picture '" + path + "'");
  out << "P6\n" << j.frame.nx << " " << j.frame.ny << "\n255\n";
  for (int iy = j.frame.ny - 1; iy >= 0; --iy)
    for (int ix = 0; ix < j.frame.nx; ++ix) {
      const std::uint8_t m = j.cell_marks[j.frame.index(ix, iy)];
      unsigned char rgb[3] = {255, 255, 255};
      const auto set = [&](int r, int g, int b) {
        rgb[0] = static_cast<unsigned char>(r);
        rgb[1] = static_cast<unsigned char>(g);
        rgb[2] = static_cast<unsigned char>(b);
      };
      using namespace nps::check;
      if (m & kModel) set(190, 190, 190);
      if (m & kCandidate) (m & kReachable) ? set(240, 220, 60) : set(60, 90, 230);
      if (m & kKept) ((m & kCandidate) && !(m & kReachable)) ? set(220, 0, 220) : set(40, 170, 60);
      if (m & kKept && !(m & kCandidate)) set(120, 210, 140);
      if (m & kCollisionTip) set(255, 0, 0);
      out.write(reinterpret_cast<const char*>(rgb), 3);
    }
}

// The --profile and --set options both subcommands take, and the config they give.
struct ProfileArgs {
  std::string profile = "generic_marlin";
  std::vector<std::pair<std::string, std::string>> sets;

  // Takes args[i] (and its value, moving 'i' on) when it is --profile or --set.
  bool take(const std::vector<std::string>& args, std::size_t& i) {
    if (args[i] != "--profile" && args[i] != "--set") return false;
    if (i + 1 >= args.size()) throw std::invalid_argument(args[i] + " needs a value");
    const std::string& value = args[++i];
    if (args[i - 1] == "--profile") {
      profile = value;
      return true;
    }
    const std::size_t eq = value.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--set takes key=value, got '" + value + "'");
    sets.emplace_back(value.substr(0, eq), value.substr(eq + 1));
    return true;
  }

  nps::PrintConfig config() const {
    nps::PrintConfig c = nps::load_profile(nps::resolve_profile_path(profile, nps::default_package_dir() + "/config/printers"));
    for (const auto& [k, v] : sets) nps::set_option(c, k, v);
    return c;
  }
};

std::string read_gcode_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read G-code file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// What the combination matrix asks of every G-code, ours or PrusaSlicer's (bench/corpus).
int replay(const std::vector<std::string>& args) {
  if (args.empty()) throw std::invalid_argument("replay needs GCODE");
  ProfileArgs profile;
  std::size_t shown = 3;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (profile.take(args, i)) continue;
    if (args[i] != "--violations" || i + 1 >= args.size())
      throw std::invalid_argument(args[i] == "--violations" ? "--violations needs a value" : "unknown argument '" + args[i] + "'");
    shown = std::stoul(args[++i]);
  }
  const nps::PrintConfig config = profile.config();
  const nps::check::MoveList moves = nps::check::read_moves(read_gcode_file(args[0]), config.extrusion_width_mm);
  const nps::check::PrintOrderReport order = nps::check::check_print_order(moves, config);
  nps::check::BeadSupportOptions o;
  o.layer_height_mm = config.layer_height_mm;
  o.first_layer_height_mm = config.first_layer_height_mm;
  o.z_distance_mm = config.support_z_distance_mm;
  o.xy_distance_mm = config.support_xy_distance_mm;
  const nps::check::BeadSupportReport beads =
      nps::check::check_bead_support(moves, nps::check::frame_for(moves, nps::Vec2::Zero(), nps::Vec2::Zero(), o.cell_mm), o);
  // Only moves after a ;TYPE: count: a start G-code's prime line is no part of the print.
  // The part alone leaves out the skirt and brim and the support, which slicers lay differently.
  double filament_mm = 0.0, part_filament_mm = 0.0;
  for (const nps::check::Move& m : moves.moves) {
    if (!m.extrusion || m.role < 0) continue;
    filament_mm += m.filament_mm;
    const std::string& role = moves.roles[static_cast<std::size_t>(m.role)];
    if (role != "Skirt/Brim" && role != "Skirt" && role.rfind("Support material", 0) != 0) part_filament_mm += m.filament_mm;
  }
  const double area = 0.25 * M_PI * config.filament_diameter_mm * config.filament_diameter_mm;
  std::printf(
      "order_violations=%zu deepest_mm=%.3f walls_on_air_pct=%.3f wall_samples=%zu extruded_mm3=%.1f part_mm3=%.1f "
      "support_mm3=%.1f\n",
      order.violations.size(), order.deepest_mm,
      beads.wall_samples > 0 ? 100.0 * beads.wall_samples_on_air / beads.wall_samples : 0.0, beads.wall_samples,
      filament_mm * area, part_filament_mm * area, beads.support_mm3);
  for (std::size_t k = 0; k < order.violations.size() && k < shown; ++k)
    std::printf("  %s\n", order.violations[k].describe().c_str());
  return 0;
}

int judge(const std::vector<std::string>& args) {
  if (args.size() < 2) throw std::invalid_argument("judge needs MODEL and GCODE");
  ProfileArgs profile;
  bool reach = true;
  std::size_t shown = 5;
  std::string image;
  for (std::size_t i = 2; i < args.size(); ++i) {
    const auto value = [&]() {
      if (i + 1 >= args.size()) throw std::invalid_argument(args[i] + " needs a value");
      return args[++i];
    };
    if (profile.take(args, i))
      continue;
    else if (args[i] == "--no-reach")
      reach = false;
    else if (args[i] == "--collisions")
      shown = std::stoul(value());
    else if (args[i] == "--image")
      image = value();
    else
      throw std::invalid_argument("unknown argument '" + args[i] + "'");
  }
  const nps::PrintConfig config = profile.config();
  nps::MeshReport report;
  nps::TriangleMesh mesh = nps::load_mesh(args[0], &report);
  nps::place_part(mesh, config);
  const std::string text = read_gcode_file(args[1]);
  const nps::check::Judgement j = nps::check::judge(mesh, text, nps::check::options_from(config), reach);
  std::printf(
      "collisions=%zu reachable_mm2=%.1f kept_mm2=%.1f kept_unreachable_mm2=%.1f ratio=%.3f path_error_mean_mm=%.4f "
      "path_error_max_mm=%.3f top_error_mean_mm=%.4f top_error_max_mm=%.3f upward_top_error_mean_mm=%.4f "
      "upward_path_error_mean_mm=%.4f\n",
      j.collisions.size(), j.reachable_mm2, j.kept_reachable_mm2, j.kept_unreachable_mm2,
      j.reachable_mm2 > 0 ? j.kept_reachable_mm2 / j.reachable_mm2 : 1.0, j.path_top.mean_mm, j.path_top.max_mm,
      j.kept_top.mean_mm, j.kept_top.max_mm, j.upward_top.mean_mm, j.upward_path_top.mean_mm);
  std::cout << j.summary(shown);
  if (!image.empty()) write_picture(j, image);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.size() >= 2 && args[0] == "parts") return write_parts(args[1], args.size() > 2 ? std::stoi(args[2]) : 50);
    if (!args.empty() && args[0] == "judge") return judge(std::vector<std::string>(args.begin() + 1, args.end()));
    if (!args.empty() && args[0] == "replay") return replay(std::vector<std::string>(args.begin() + 1, args.end()));
    std::fputs(kUsage, stderr);
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "nps_check: %s\n", error.what());
    return 1;
  }
}
