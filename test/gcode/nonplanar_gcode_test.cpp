// Tests of the G-code of nonplanar paths: volume from the XY length, safe travels, Z speed limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "nonplanar_slicer/gcode/gcode_generator.hpp"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/gcode/print_time_estimator.hpp"

namespace nps {
namespace {

constexpr double kPi = 3.14159265358979323846;

ExtrusionPath line_path(ExtrusionRole role, std::vector<Vec3> points, double height,
                        bool nonplanar) {
  ExtrusionPath path;
  path.role = role;
  path.points = std::move(points);
  path.width_mm = 0.45;
  path.height_mm = height;
  path.nonplanar = nonplanar;
  return path;
}

// 'segments' equal pieces of the straight line 'from'..'to', as a projected shell would be.
std::vector<Vec3> subdivided(const Vec3& from, const Vec3& to, int segments) {
  std::vector<Vec3> points;
  for (int i = 0; i <= segments; ++i) points.push_back(from + (to - from) * (double(i) / segments));
  return points;
}

LayerToolpaths layer_at(int index, double z, double height) {
  LayerToolpaths layer;
  layer.index = index;
  layer.z_mm = z;
  layer.height_mm = height;
  return layer;
}

PrintConfig nonplanar_test_config() {
  PrintConfig config;
  config.retract_length_mm = 1.0;
  config.retract_before_travel_mm = 2.0;
  config.retract_lift_mm = 0.0;
  return config;
}

ParsedGcode generate_parsed(const std::vector<LayerToolpaths>& layers, const PrintConfig& config,
                            GcodeStats* stats = nullptr) {
  std::ostringstream out;
  const GcodeStats result = generate_gcode(layers, config, out);
  if (stats != nullptr) *stats = result;
  return read_gcode_text(out.str(), "generated");
}

double filament_area_mm2(const PrintConfig& config) {
  return kPi * 0.25 * config.filament_diameter_mm * config.filament_diameter_mm;
}

// Planar layers 0..4, then at layer 5 a nonplanar ramp from z 0.4 to z 3 over 10 mm of X.
std::vector<LayerToolpaths> planar_layers_and_a_ramp() {
  std::vector<LayerToolpaths> layers;
  for (int i = 0; i < 5; ++i) {
    const double z = 0.2 * (i + 1);
    LayerToolpaths layer = layer_at(i, z, 0.2);
    layer.paths.push_back(
        line_path(ExtrusionRole::SolidInfill, {{40, 40, z}, {60, 40, z}, {60, 45, z}}, 0.2, false));
    layers.push_back(layer);
  }
  LayerToolpaths top = layer_at(5, 3.0, 0.2);
  top.paths.push_back(line_path(ExtrusionRole::TopSolidInfill,
                                subdivided({10, 10, 0.4}, {20, 10, 3.0}, 10), 0.2, true));
  layers.push_back(top);
  return layers;
}

TEST(NonplanarGcode, RampExtrudesCrossSectionTimesItsXyLength) {
  const PrintConfig config = nonplanar_test_config();
  const ParsedGcode parsed = generate_parsed(planar_layers_and_a_ramp(), config);
  double ramp_volume = 0.0;
  for (const GcodeMove& move : parsed.moves) {
    if (move.is_extrusion && move.layer == 5)
      ramp_volume += move.filament_mm() * filament_area_mm2(config);
  }
  const double area = extrusion_cross_section_mm2(0.45, 0.2);
  const double xy_volume = area * 10.0;
  const double length_3d = std::hypot(10.0, 2.6);
  EXPECT_NEAR(ramp_volume / xy_volume, 1.0, 1e-3)
      << "expected " << xy_volume << " mm3 (XY length), got " << ramp_volume;
  EXPECT_GT(std::abs(ramp_volume / (area * length_3d) - 1.0), 0.02)
      << "the 3D length would give " << area * length_3d << " mm3";
}

TEST(NonplanarGcode, PlanarPathsExtrudeCrossSectionTimesTheirLength) {
  const PrintConfig config = nonplanar_test_config();
  const ParsedGcode parsed = generate_parsed(planar_layers_and_a_ramp(), config);
  const double per_mm = extrusion_cross_section_mm2(0.45, 0.2) / filament_area_mm2(config);
  int planar_moves = 0;
  for (const GcodeMove& move : parsed.moves) {
    if (!move.is_extrusion || move.layer >= 5) continue;
    EXPECT_NEAR(move.filament_mm(), move.length_mm() * per_mm, 1e-5) << "line " << move.line;
    ++planar_moves;
  }
  EXPECT_EQ(planar_moves, 10);
}

// Z of the straight segment 'a'..'b' at parameter 't'.
double z_at(const GcodeMove& move, double t) {
  return move.from.z() + t * (move.to.z() - move.from.z());
}

// The highest Z of the part of 'segment' within 'radius' of 'point' in XY (-inf when none):
// the parameter interval where the segment is inside the circle, then Z at its ends.
double max_z_within(const GcodeMove& segment, const Vec2& point, double radius) {
  const Vec2 a = segment.from.head<2>();
  const Vec2 d = segment.to.head<2>() - a;
  const double dd = d.squaredNorm();
  if (dd == 0.0) {
    if ((a - point).norm() > radius) return -INFINITY;
    return std::max(segment.from.z(), segment.to.z());
  }
  // |a + t d - point|^2 = radius^2
  const Vec2 f = a - point;
  const double b = f.dot(d);
  const double c = f.squaredNorm() - radius * radius;
  const double discriminant = b * b - dd * c;
  if (discriminant < 0.0) return -INFINITY;
  const double root = std::sqrt(discriminant);
  const double t0 = std::max(0.0, (-b - root) / dd);
  const double t1 = std::min(1.0, (-b + root) / dd);
  if (t0 > t1) return -INFINITY;
  return std::max(z_at(segment, t0), z_at(segment, t1));
}

// Checks, independently of the generator's height map, that no travel passes below material
// printed before it: samples every 0.1 mm against extrusions within 0.3 mm in XY.
void expect_travels_above_printed(const ParsedGcode& parsed) {
  std::vector<GcodeMove> printed;
  int travels_checked = 0;
  for (const GcodeMove& move : parsed.moves) {
    if (move.is_extrusion) {
      printed.push_back(move);
      continue;
    }
    if (!move.is_travel || move.layer < 0) continue;
    ++travels_checked;
    const int samples = std::max(1, static_cast<int>(std::ceil(move.length_mm() / 0.1)));
    for (int i = 0; i <= samples; ++i) {
      const double t = static_cast<double>(i) / samples;
      const Vec3 sample = move.from + t * (move.to - move.from);
      double highest = -INFINITY;
      for (const GcodeMove& segment : printed) {
        highest = std::max(highest, max_z_within(segment, sample.head<2>(), 0.3));
      }
      ASSERT_GE(sample.z(), highest - 1e-6)
          << "travel at line " << move.line << " from " << move.from.transpose() << " to "
          << move.to.transpose() << " passes " << sample.transpose()
          << " below material printed at Z " << highest;
    }
  }
  EXPECT_GT(travels_checked, 10);
}

// The moves the generator writes (the start template's own F is the user's).
void expect_z_speed_within(const ParsedGcode& parsed, double max_z_mm_s) {
  for (const GcodeMove& move : parsed.moves) {
    const double length = move.length_mm();
    if (length == 0.0 || move.layer < 0) continue;
    EXPECT_LE(std::abs(move.to.z() - move.from.z()) / length * move.feedrate_mm_s,
              max_z_mm_s + 1e-9)
        << "line " << move.line;
  }
}

// A block 10 mm tall in the middle (planar layers of 0.5 mm), then in 'last_z' a nonplanar
// ramp left of it (lines rising from z 1 to 3, each starting low), a low nonplanar line right
// of it, and another low one on the left: the travels between them cross the block.
std::vector<LayerToolpaths> tall_block_between_nonplanar_paths(double last_z) {
  std::vector<LayerToolpaths> layers;
  for (int i = 0; i < 20; ++i) {
    const double z = 0.5 * (i + 1);
    LayerToolpaths layer = layer_at(i, z, 0.5);
    for (int column = 0; column <= 10; ++column) {
      const double x = 45.0 + column;
      const double y0 = column % 2 == 0 ? 0.0 : 10.0;
      layer.paths.push_back(
          line_path(ExtrusionRole::SolidInfill, {{x, y0, z}, {x, 10.0 - y0, z}}, 0.5, false));
    }
    layers.push_back(layer);
  }
  LayerToolpaths top = layer_at(20, last_z, 0.2);
  for (int row = 0; row < 12; ++row) {
    const double y = 0.45 * row;
    top.paths.push_back(line_path(ExtrusionRole::TopSolidInfill,
                                  subdivided({20, y, 1.0}, {30, y, 3.0}, 20), 0.2, true));
  }
  top.paths.push_back(line_path(ExtrusionRole::TopSolidInfill,
                                subdivided({65, 5, 0.6}, {80, 5, 1.5}, 15), 0.2, true));
  top.paths.push_back(line_path(ExtrusionRole::TopSolidInfill,
                                subdivided({65, 8, 0.6}, {75, 8, 1.0}, 10), 0.2, true));
  top.paths.push_back(line_path(ExtrusionRole::TopSolidInfill,
                                subdivided({15, 8, 0.8}, {18, 8, 1.0}, 3), 0.2, true));
  layers.push_back(top);
  return layers;
}

TEST(NonplanarGcode, TravelsNeverPassBelowPrintedMaterial) {
  for (const double before_travel : {2.0, 100.0}) {
    for (const double lift : {0.0, 0.4}) {
      SCOPED_TRACE("retract_before_travel_mm " + std::to_string(before_travel) +
                   ", retract_lift_mm " + std::to_string(lift));
      PrintConfig config = nonplanar_test_config();
      config.retract_before_travel_mm = before_travel;  // 100: every travel counts as short
      config.retract_lift_mm = lift;
      const ParsedGcode parsed = generate_parsed(tall_block_between_nonplanar_paths(10.0), config);
      expect_travels_above_printed(parsed);
      expect_z_speed_within(parsed, config.machine_max_feedrate_z_mm_s);
    }
  }
}

TEST(NonplanarGcode, TravelOverMaterialAboveTheLayerKeepsAClearance) {
  // The last layer says z 3, below the 10 mm block: the travels must still clear the block.
  const PrintConfig config = nonplanar_test_config();
  const ParsedGcode parsed = generate_parsed(tall_block_between_nonplanar_paths(3.0), config);
  expect_travels_above_printed(parsed);
  double highest_crossing = 0.0;
  for (const GcodeMove& move : parsed.moves) {
    const bool crosses_block =
        std::min(move.from.x(), move.to.x()) < 45.0 && std::max(move.from.x(), move.to.x()) > 55.0;
    if (move.is_travel && move.layer == 20 && crosses_block) {
      highest_crossing = std::max(highest_crossing, std::min(move.from.z(), move.to.z()));
    }
  }
  EXPECT_NEAR(highest_crossing, 10.2, 1e-9) << "the block top plus the 0.2 mm clearance";
}

TEST(NonplanarGcode, SteepMoveIsWrittenAndTimedAtTheZAxisLimit) {
  PrintConfig config = nonplanar_test_config();
  config.top_solid_infill_speed_mm_s = 200.0;
  config.machine_max_feedrate_z_mm_s = 12.0;
  LayerToolpaths first = layer_at(0, 0.2, 0.2);
  first.paths.push_back(
      line_path(ExtrusionRole::Perimeter, {{40, 40, 0.2}, {60, 40, 0.2}}, 0.2, false));
  LayerToolpaths second = layer_at(1, 6.0, 0.2);
  const double rise = 30.0 * kPi / 180.0;
  const Vec3 start(50, 50, 1);
  second.paths.push_back(line_path(ExtrusionRole::TopSolidInfill,
                                   {start, start + 10.0 * Vec3(std::cos(rise), 0, std::sin(rise))},
                                   0.2, true));
  const ParsedGcode parsed = generate_parsed({first, second}, config);
  expect_z_speed_within(parsed, 12.0);

  const auto steep = std::find_if(parsed.moves.begin(), parsed.moves.end(), [](const GcodeMove& m) {
    return m.is_extrusion && m.to.z() > m.from.z();
  });
  ASSERT_NE(steep, parsed.moves.end());
  const double length = steep->length_mm();
  const double dz = steep->to.z() - steep->from.z();
  const double limit = 12.0 * length / dz;  // about 24 mm/s at 30 degrees
  EXPECT_LE(steep->feedrate_mm_s, limit + 1e-9);
  EXPECT_GT(steep->feedrate_mm_s, limit - 1.0 / 60.0) << "F is the limit in whole mm/min";

  // Alone, the move starts and ends at its jerk-safe speed and accelerates as its axes allow.
  const MotionLimits limits = motion_limits_from(config);
  const Vec3 unit = (steep->to - steep->from) / length;
  const double e_per_mm = steep->filament_mm() / length;
  const double speed = steep->feedrate_mm_s;
  const double start_speed =
      std::min({speed, limits.max_jerk_xy_mm_s / unit.head<2>().norm(),
                limits.max_jerk_z_mm_s / unit.z(), limits.max_jerk_e_mm_s / e_per_mm});
  const double acceleration = std::min(
      {limits.acceleration_mm_s2, limits.max_acceleration_mm_s2[0] / unit.x(),
       limits.max_acceleration_mm_s2[2] / unit.z(), limits.max_acceleration_mm_s2[3] / e_per_mm});
  const double expected =
      length / speed + std::pow(speed - start_speed, 2) / (acceleration * speed);
  EXPECT_NEAR(estimate_move_times_s({*steep}, limits)[0], expected, 1e-9);

  // In the program its time is the cruise time plus at most both ramps.
  const std::vector<double> times = estimate_move_times_s(parsed.moves, limits);
  const double in_program = times[static_cast<std::size_t>(steep - parsed.moves.begin())];
  EXPECT_GE(in_program, length / speed - 1e-9);
  EXPECT_LE(in_program, length / speed + speed / acceleration + 1e-9);
}

}  // namespace
}  // namespace nps
