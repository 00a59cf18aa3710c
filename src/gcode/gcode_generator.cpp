// generate_gcode: the print as Marlin G-code, from the start template to the statistics footer.
#include "nonplanar_slicer/gcode/gcode_generator.hpp"

#include <algorithm>
#include <limits>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "nonplanar_slicer/config/option_table.hpp"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/gcode/gcode_writer.hpp"
#include "nonplanar_slicer/gcode/layer_cooling.hpp"
#include "nonplanar_slicer/gcode/printed_height_map.hpp"
#include "nonplanar_slicer/gcode/print_time_estimator.hpp"

namespace nps {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Cells of the printed height map: finer than a line width so neighbouring lines of a slope
// keep their own heights.
constexpr double kHeightMapCellMm = 0.25;
constexpr double kHeightMapMarginMm = 2.0;
// Rings of the head up to this radius are looked up cell by cell, wider ones by blocks.
constexpr double kExactRingMm = 1.5;
// Beads this far below the lowest travel still count, for rounding and bead height.
constexpr double kHeightMapFloorMarginMm = 1.0;
// How far a lifted travel stays above the highest material it crosses when that material is
// higher than both of its ends (so the nozzle does not graze the top of a tall part).
constexpr double kTravelClearanceMm = 0.2;

double role_speed_mm_s(const PrintConfig& config, ExtrusionRole role) {
  switch (role) {
    case ExtrusionRole::ExternalPerimeter: return config.external_perimeter_speed_mm_s;
    case ExtrusionRole::Perimeter: return config.perimeter_speed_mm_s;
    case ExtrusionRole::GapFill: return config.gap_fill_speed_mm_s;
    case ExtrusionRole::InternalInfill: return config.infill_speed_mm_s;
    case ExtrusionRole::SolidInfill:
    case ExtrusionRole::BottomSolidInfill: return config.solid_infill_speed_mm_s;
    case ExtrusionRole::TopSolidInfill: return config.top_solid_infill_speed_mm_s;
    case ExtrusionRole::Skirt:
    case ExtrusionRole::Brim: return config.skirt_speed_mm_s;
    case ExtrusionRole::Ironing: return config.ironing_speed_mm_s;
    case ExtrusionRole::BridgeInfill: return config.bridge_speed_mm_s;
    case ExtrusionRole::OverhangPerimeter: return config.overhang_speed_mm_s;
    case ExtrusionRole::SupportMaterial: return config.support_speed_mm_s;
    case ExtrusionRole::SupportInterface: return config.support_interface_speed_mm_s;
  }
  return config.perimeter_speed_mm_s;
}

// True when a line of 'gcode' starts with one of 'codes' (so the user's template heats itself).
bool has_command(const std::string& gcode, std::initializer_list<const char*> codes) {
  std::istringstream lines(gcode);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    for (char& c : first) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    for (const char* code : codes) {
      if (first == code) return true;
    }
  }
  return false;
}

// A ring of the head around the nozzle: within 'radius_mm' of the tip (and beyond the ring
// before), no part of the head is lower than 'lowest_mm' above the tip.
struct HeadRing {
  double radius_mm;
  double lowest_mm;
};

// The head's rings of doubling radius from 1 mm, each one cell wider on both sides (material
// and head are known to a cell); none without a head.
std::vector<HeadRing> head_rings(const HeadUnderside* head) {
  std::vector<HeadRing> rings;
  if (!head) return rings;
  const double cell = head->cell_mm();
  const double reach = head->reach_cells() * cell;
  for (double inner = 0.0, outer = 1.0; inner < reach + cell; inner = outer, outer *= 2.0) {
    float lowest = HeadUnderside::kNone;
    const int r = std::min(head->radius_cells(), static_cast<int>(std::ceil(outer / cell)) + 1);
    // In cells, squared: inner - 1 <= |d| <= outer + 1.
    const double near = std::max(0.0, inner / cell - 1.0), far = outer / cell + 1.0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const double d2 = static_cast<double>(dx) * dx + static_cast<double>(dy) * dy;
        if (d2 >= near * near && d2 <= far * far) lowest = std::min(lowest, head->lowest(dx, dy));
      }
    if (lowest != HeadUnderside::kNone) rings.push_back({outer + cell, lowest});
  }
  return rings;
}

// Where a travel goes: straight to its target, or up to 'cruise_z' (before the retract lift),
// across and down.
struct TravelPlan {
  bool straight = false;
  double cruise_z = 0.0;
};

// Writes one print: owns the writer and the state that spans layers (type, width, height).
class GcodeGeneration {
 public:
  GcodeGeneration(const PrintConfig& config, std::ostream& out, PrintedHeightMap height_map,
                  std::vector<HeadRing> head_rings)
      : config_(config),
        writer_(out, config.use_relative_e_distances),
        printed_(std::move(height_map)),
        nozzle_radius_mm_(0.5 * std::max(config.nozzle_diameter_mm, config.extrusion_width_mm)),
        filament_area_mm2_(kPi * 0.25 * config.filament_diameter_mm * config.filament_diameter_mm),
        z_speed_mm_s_(std::min(config.travel_speed_mm_s, config.machine_max_feedrate_z_mm_s)),
        head_rings_(std::move(head_rings)) {}

  void write_start() {
    const std::string start = fill_gcode_template(config_.start_gcode, config_, "start_gcode");
    writer_.write_line("; generated by nonplanar_slicer");
    writer_.write_line("; printer_name = " + config_.printer_name);
    writer_.write_line("G21 ; millimetres");
    writer_.write_line("G90 ; absolute coordinates");
    const int bed = config_.first_layer_bed_temperature_c;
    const int nozzle = config_.first_layer_temperature_c;
    if (bed > 0 && !has_command(start, {"M140", "M190"})) {
      writer_.write_line("M190 S" + std::to_string(bed) + " ; heat the bed and wait");
    }
    if (nozzle > 0 && !has_command(start, {"M104", "M109"})) {
      writer_.write_line("M109 S" + std::to_string(nozzle) + " ; heat the nozzle and wait");
    }
    writer_.write_lines(start);
    // Marlin starts at 0,0,0 like the reader: what the start G-code does is timed the same way
    // a reader of the whole file would time it.
    ParsedGcode start_program = read_gcode_text(start, "start_gcode");
    start_moves_ = std::move(start_program.moves);
    writer_.assume_position(start_program.end_position);
    writer_.write_line("G90");
    writer_.write_line(config_.use_relative_e_distances ? "M83 ; relative E" : "M82 ; absolute E");
    writer_.write_line("G92 E0");
    if (config_.disable_fan_first_layers > 0 || config_.fan_speed_percent == 0) {
      writer_.write_line("M107");
      fan_percent_ = 0;
    }
  }

  // The slow-down and fan of every layer, decided from a first, timed run (empty: none).
  void set_cooling(std::vector<LayerCooling> cooling) { cooling_ = std::move(cooling); }
  const std::vector<GcodeMove>& moves() const { return writer_.moves(); }
  // Only times the print: moves are recorded, no text is made.
  void time_only() { writer_.set_text_wanted(false); }
  void reserve_moves(std::size_t count) { writer_.reserve_moves(count); }
  // The travels this generation planned, in order.
  std::vector<TravelPlan> take_travels() { return std::move(travels_); }
  // Takes every travel from 'travels' (of an earlier generation of the same layers) instead of
  // the height map, which then stays empty.
  void replay_travels(const std::vector<TravelPlan>* travels) { replay_ = travels; }

  void write_layer(const LayerToolpaths& layer, int position, int layer_total) {
    writer_.set_layer(position);
    writer_.write_line(";LAYER_CHANGE");
    writer_.write_line(";Z:" + format_number(layer.z_mm, 3));
    writer_.write_line(";HEIGHT:" + format_number(layer.height_mm, 3));
    last_height_mm_ = layer.height_mm;
    writer_.reset_e();
    if (position == 1 && layer_total >= 2) write_temperatures_after_first_layer();
    speed_factor_ = 1.0;
    int fan = position < config_.disable_fan_first_layers ? 0 : config_.fan_speed_percent;
    if (static_cast<std::size_t>(position) < cooling_.size()) {
      const LayerCooling& cooling = cooling_[static_cast<std::size_t>(position)];
      fan = cooling.fan_percent;
      speed_factor_ = cooling.speed_factor;
      if (speed_factor_ < 1.0) {
        writer_.write_line("; cooling: the layer would take " + format_number(cooling.time_s, 2) +
                           " s, extrusions slowed to " + format_number(100.0 * speed_factor_, 1) + " %");
      }
    }
    set_fan(fan);
    change_layer_height(layer);
    for (const ExtrusionPath& path : layer.paths) {
      if (path.points.size() < 2) continue;
      travel_to(path.points.front(), layer.z_mm);
      // A sequential print starts each part with a layer at the first layer's height.
      extrude(path, layer, position == 0 || layer.z_mm <= config_.first_layer_height_mm + 1e-9);
    }
  }

  GcodeStats write_end(int layer_count) {
    writer_.retract(config_.retract_length_mm, config_.retract_speed_mm_s);
    writer_.write_lines(fill_gcode_template(config_.end_gcode, config_, "end_gcode"));

    GcodeStats stats;
    stats.layer_count = layer_count;
    for (const GcodeMove& move : writer_.moves()) {
      if (!move.is_extrusion) continue;
      stats.filament_mm += move.filament_mm();
      stats.max_z_mm = std::max(stats.max_z_mm, move.to.z());
    }
    stats.filament_volume_mm3 = stats.filament_mm * filament_area_mm2_;
    stats.filament_g = stats.filament_volume_mm3 / 1000.0 * config_.filament_density_g_cm3;
    std::vector<GcodeMove> timed = start_moves_;
    timed.insert(timed.end(), writer_.moves().begin(), writer_.moves().end());
    stats.estimated_time_s = estimate_print_time_s(timed, motion_limits_from(config_));

    writer_.write_line("");
    writer_.write_line("; filament used [mm] = " + format_number(stats.filament_mm, 2));
    writer_.write_line("; filament used [cm3] = " +
                       format_number(stats.filament_volume_mm3 / 1000.0, 2));
    writer_.write_line("; filament used [g] = " + format_number(stats.filament_g, 2));
    writer_.write_line("; estimated printing time (normal mode) = " +
                       format_duration(stats.estimated_time_s));
    write_settings();
    stats.line_count = writer_.line_count();
    return stats;
  }

 private:
  void set_fan(int percent) {
    if (percent == fan_percent_) return;
    if (percent <= 0) {
      writer_.write_line("M107");
    } else {
      writer_.write_line("M106 S" + std::to_string(std::lround(percent * 255.0 / 100.0)));
    }
    fan_percent_ = percent;
  }

  void write_temperatures_after_first_layer() {
    if (config_.temperature_c > 0 &&
        config_.temperature_c != config_.first_layer_temperature_c) {
      writer_.write_line("M104 S" + std::to_string(config_.temperature_c));
    }
    if (config_.bed_temperature_c != config_.first_layer_bed_temperature_c) {
      writer_.write_line("M140 S" + std::to_string(config_.bed_temperature_c));
    }
  }

  // The layer change move: up to the layer (never down onto what was printed), retracting
  // and lifting first when the way to the layer's first path is long.
  void change_layer_height(const LayerToolpaths& layer) {
    const auto first = std::find_if(layer.paths.begin(), layer.paths.end(),
                                    [](const ExtrusionPath& path) { return path.points.size() >= 2; });
    const Vec3& position = writer_.position();
    if (first != layer.paths.end() && writer_.position_known() &&
        is_long_travel(position, first->points.front())) {
      writer_.retract(config_.retract_length_mm, config_.retract_speed_mm_s);
    }
    const double lift = writer_.retracted() ? config_.retract_lift_mm : 0.0;
    const double z = writer_.position_known() ? std::max(position.z(), layer.z_mm + lift)
                                              : layer.z_mm + lift;
    move_z(z);
  }

  // The fastest speed up to 'speed_mm_s' at which the move 'from'..'to' keeps the Z axis within
  // machine_max_feedrate_z_mm_s. A limited speed is rounded down to the whole mm/min the writer
  // writes, so the F in the file obeys the limit and the time estimate (which clamps per axis
  // again) times exactly that F.
  double z_limited_speed_mm_s(const Vec3& from, const Vec3& to, double speed_mm_s) const {
    const double dz = std::abs(to.z() - from.z());
    const double max_z = config_.machine_max_feedrate_z_mm_s;
    if (dz == 0.0 || max_z <= 0.0) return speed_mm_s;
    const double limit_mm_min = max_z * (to - from).norm() / dz * 60.0;
    if (std::round(speed_mm_s * 60.0) <= limit_mm_min) return speed_mm_s;
    return std::max(1.0, std::floor(limit_mm_min)) / 60.0;
  }

  void move_to(const Vec3& target, double filament_mm, double speed_mm_s) {
    const Vec3 rounded_target = GcodeWriter::rounded(target);
    writer_.move_to(rounded_target, filament_mm,
                    z_limited_speed_mm_s(writer_.position(), rounded_target, speed_mm_s));
  }

  void move_z(double z_mm) {
    Vec3 target = writer_.position();
    target.z() = z_mm;
    writer_.move_z(z_mm, z_limited_speed_mm_s(writer_.position(), GcodeWriter::rounded(target),
                                              z_speed_mm_s_));
  }

  bool is_long_travel(const Vec3& from, const Vec3& to) const {
    return (GcodeWriter::rounded(to) - from).norm() > config_.retract_before_travel_mm;
  }

  // Travel rule (see generate_gcode): a short travel whose straight line (Z interpolated) is
  // nowhere below the printed height map goes straight, also in Z (neighbouring points of one
  // surface). Any other travel retracts, rises vertically to the cruise height, crosses
  // horizontally, comes down vertically onto the target and unretracts. The cruise height is
  // the highest of the current Z, the target Z and the layer Z; when the material within a
  // nozzle radius of the way is higher than all of them, it is that material plus
  // kTravelClearanceMm instead; retract_lift_mm comes on top while retracted.
  void travel_to(const Vec3& point, double layer_z) {
    const Vec3 target = GcodeWriter::rounded(point);
    const Vec3 position = writer_.position();
    const bool known = writer_.position_known();
    const TravelPlan plan = plan_travel(position, target, known, layer_z);
    if (plan.straight) {
      move_to(target, 0.0, config_.travel_speed_mm_s);
      return;
    }
    if (known) writer_.retract(config_.retract_length_mm, config_.retract_speed_mm_s);
    const double lift = writer_.retracted() ? config_.retract_lift_mm : 0.0;
    const double safe_z = known ? std::max(position.z(), plan.cruise_z + lift) : plan.cruise_z + lift;
    if (!known || safe_z > position.z()) move_z(safe_z);
    move_to(Vec3(target.x(), target.y(), safe_z), 0.0, config_.travel_speed_mm_s);
    move_z(target.z());
    writer_.unretract(config_.retract_speed_mm_s);
  }

  // What a travel does, from the printed height map; a replaying generation takes it from
  // the recording of an earlier one instead (speeds never change where a travel goes).
  TravelPlan plan_travel(const Vec3& position, const Vec3& target, bool known, double layer_z) {
    if (replay_) {
      if (replay_next_ >= replay_->size()) throw std::logic_error("generate_gcode: travel replay ran out of travels");
      return (*replay_)[replay_next_++];
    }
    TravelPlan plan;
    if (known && !is_long_travel(position, target) &&
        printed_.move_stays_above(position, target, nozzle_radius_mm_)) {
      plan.straight = true;
    } else {
      double cruise = std::max(target.z(), layer_z);
      if (known) {
        const double highest = printed_.max_height_near(position, target, nozzle_radius_mm_);
        if (highest > std::max(cruise, position.z())) cruise = highest + kTravelClearanceMm;
        // The rest of the head, around the nozzle, over material beside the way.
        for (const HeadRing& ring : head_rings_) {
          // Small rings cell by cell; wide ones by blocks, which err on the high side.
          const double highest_in_ring = ring.radius_mm <= kExactRingMm
                                             ? printed_.max_height_near(position, target, ring.radius_mm)
                                             : printed_.max_height_around(position, target, ring.radius_mm);
          const double need = highest_in_ring - ring.lowest_mm;
          if (need > std::max(cruise, position.z())) cruise = need + kTravelClearanceMm;
        }
      }
      plan.cruise_z = cruise;
    }
    travels_.push_back(plan);
    return plan;
  }

  void extrude(const ExtrusionPath& path, const LayerToolpaths& layer, bool first_layer) {
    writer_.unretract(config_.retract_speed_mm_s);
    const std::string type = role_name(path.role);
    if (type != last_type_) {
      writer_.write_line(";TYPE:" + type);
      writer_.set_type(type);
      last_type_ = type;
    }
    // Which nonplanar shell a path belongs to, for G-code readers that judge the surfaces.
    const std::string shell = path.nonplanar ? "surface " + std::to_string(path.surface_id) + " depth " +
                                                   format_number(path.surface_depth_mm, 3)
                                             : "none";
    if (shell != last_shell_) {
      writer_.write_line(";NONPLANAR:" + shell);
      last_shell_ = shell;
    }
    if (path.width_mm != last_width_mm_) {
      writer_.write_line(";WIDTH:" + format_number(path.width_mm, 3));
      writer_.set_width(path.width_mm);
      last_width_mm_ = path.width_mm;
    }
    const double height = path.height_mm > 0.0 ? path.height_mm : layer.height_mm;
    if (height != last_height_mm_) {
      writer_.write_line(";HEIGHT:" + format_number(height, 3));
      last_height_mm_ = height;
    }
    const double filament_per_mm = extrusion_cross_section_mm2(path.width_mm, height) *
                                   path.flow_factor * config_.extrusion_multiplier /
                                   filament_area_mm2_;
    const double speed = slowed_speed_mm_s(
        first_layer ? config_.first_layer_speed_mm_s : role_speed_mm_s(config_, path.role), speed_factor_,
        config_.min_print_speed_mm_s);
    const bool beads = path.bead_heights_mm.size() == path.points.size();
    std::size_t at = 0;  // the point the nozzle stands on
    for (std::size_t i = 1; i < path.points.size(); ++i) {
      const Vec3 from = writer_.position();
      const Vec3 target = GcodeWriter::rounded(path.points[i]);
      if (target == from) continue;
      // The bead under a contoured segment grows or shrinks linearly between its ends; the
      // line spacing stays the one laid out for 'height', so the volume scales with the bead.
      const double bead = beads ? 0.5 * (path.bead_heights_mm[at] + path.bead_heights_mm[i]) : height;
      move_to(target, filled_length_mm(from, target) * filament_per_mm * bead / height, speed);
      if (!replay_) printed_.add_extrusion(from, target, 0.5 * path.width_mm);
      at = i;
    }
  }

  // The length whose width x height cross-section a segment fills. A line of a nonplanar
  // shell or a contoured top owns a strip of the line spacing in XY and the bead's vertical
  // height: the surface's real 3D spacing of neighbouring lines times the shell's thickness
  // normal to it come to that same volume, whatever the curvature (thesis 4.4.2), so the
  // horizontal length is the one that fills it. surface_flow_correction = false extrudes by the
  // 3D length, as Slic3r (and the thesis's fork) do, which over-fills every slope along a line.
  double filled_length_mm(const Vec3& from, const Vec3& to) const {
    return config_.surface_flow_correction ? (to - from).head<2>().norm() : (to - from).norm();
  }

  // Every option, so a G-code file tells how it was made.
  void write_settings() {
    writer_.write_line("");
    writer_.write_line("; nonplanar_slicer settings");
    for (const OptionSpec& spec : option_table()) {
      const std::string key = spec.key;
      if (key == "start_gcode" || key == "end_gcode") continue;
      writer_.write_line("; " + key + " = " + *format_option(config_, key));
    }
  }

  const PrintConfig& config_;
  GcodeWriter writer_;
  PrintedHeightMap printed_;  // the highest Z extruded so far, for safe travels
  const double nozzle_radius_mm_;
  const double filament_area_mm2_;
  const double z_speed_mm_s_;
  std::vector<GcodeMove> start_moves_;
  std::vector<HeadRing> head_rings_;
  std::vector<TravelPlan> travels_;
  const std::vector<TravelPlan>* replay_ = nullptr;
  std::size_t replay_next_ = 0;
  std::string last_type_;
  std::string last_shell_ = "none";
  double last_width_mm_ = -1.0;
  double last_height_mm_ = -1.0;
  std::vector<LayerCooling> cooling_;
  double speed_factor_ = 1.0;  // of the layer being written
  int fan_percent_ = -1;       // -1: not set yet
};

// Travels only ever go below the layer's height towards a nonplanar or contoured path, or down
// to the first layer of the next part of a sequential print (a layer lower than one before it),
// so none goes lower than the lowest such point; material under it cannot be in the way.
double lowest_travel_z(const std::vector<LayerToolpaths>& layers) {
  double lowest = std::numeric_limits<double>::infinity();
  double highest_layer = -std::numeric_limits<double>::infinity();
  for (const LayerToolpaths& layer : layers) {
    if (layer.z_mm < highest_layer) lowest = std::min(lowest, layer.z_mm - layer.height_mm);
    highest_layer = std::max(highest_layer, layer.z_mm);
    for (const ExtrusionPath& path : layer.paths) {
      if (!path.nonplanar && !path.contoured) continue;
      for (const Vec3& p : path.points) lowest = std::min(lowest, p.z());
    }
  }
  return lowest;
}

}  // namespace

double extrusion_cross_section_mm2(double width_mm, double height_mm) {
  if (width_mm <= 0.0 || height_mm <= 0.0) return 0.0;
  if (width_mm < height_mm) return kPi * 0.25 * width_mm * height_mm;
  return (width_mm - height_mm) * height_mm + kPi * 0.25 * height_mm * height_mm;
}

GcodeStats generate_gcode(const std::vector<LayerToolpaths>& layers, const PrintConfig& config,
                          std::ostream& out, const ProgressCallback& progress, const HeadUnderside* head) {
  PrintedHeightMap height_map = PrintedHeightMap::covering(layers, kHeightMapCellMm, kHeightMapMarginMm);
  height_map.set_floor(lowest_travel_z(layers) - kHeightMapFloorMarginMm);
  const std::vector<HeadRing> rings = head_rings(head);
  const int layer_count = static_cast<int>(layers.size());
  const CoolingOptions cooling = cooling_options(config);
  const bool timed_first = cooling_needs_layer_times(cooling);
  // With cooling the layers are written twice: first to nowhere, to time them as planned.
  const double pass_share = timed_first ? 0.5 : 1.0;
  // Every path point is a move; each travel adds up to five (retract, up, across, down, unretract).
  std::size_t expected_moves = 64;
  for (const LayerToolpaths& layer : layers)
    for (const ExtrusionPath& path : layer.paths) expected_moves += path.points.size() + 5;
  std::vector<LayerCooling> cooling_plan;
  std::vector<TravelPlan> travels;
  if (timed_first) {
    std::ostream discard(nullptr);
    GcodeGeneration timing(config, discard, std::move(height_map), rings);
    timing.time_only();
    timing.reserve_moves(expected_moves);
    timing.write_start();
    for (int i = 0; i < layer_count; ++i) {
      report_progress(progress, {"gcode", pass_share * i / std::max(1, layer_count), i});
      timing.write_layer(layers[i], i, layer_count);
    }
    cooling_plan = plan_cooling(timing.moves(), layer_count, cooling, motion_limits_from(config));
    travels = timing.take_travels();
    height_map = PrintedHeightMap(Vec2(0, 0), Vec2(-1, -1), kHeightMapCellMm);
  }
  // The slow-down changes speeds, never where the head goes: the written pass repeats the
  // timed pass's travels instead of asking the height map again.
  GcodeGeneration generation(config, out, std::move(height_map), rings);
  if (timed_first) generation.replay_travels(&travels);
  generation.reserve_moves(expected_moves);
  generation.set_cooling(std::move(cooling_plan));
  generation.write_start();
  for (int i = 0; i < layer_count; ++i) {
    report_progress(progress, {"gcode", 1.0 - pass_share + pass_share * i / std::max(1, layer_count), i});
    generation.write_layer(layers[i], i, layer_count);
  }
  GcodeStats stats = generation.write_end(layer_count);
  report_progress(progress, {"gcode", 1.0, -1});
  return stats;
}

}  // namespace nps
