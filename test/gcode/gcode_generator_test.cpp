// Tests of generate_gcode: hand-made toolpaths printed, read back, and checked for what a print needs.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/gcode/gcode_generator.hpp"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/gcode/print_time_estimator.hpp"

namespace nps {
namespace {

constexpr double kPi = 3.14159265358979323846;

ExtrusionPath make_path(ExtrusionRole role, std::vector<Vec3> points, double height) {
  ExtrusionPath path;
  path.role = role;
  path.points = std::move(points);
  path.width_mm = 0.45;
  path.height_mm = height;
  path.closed = path.points.front() == path.points.back();
  return path;
}

ExtrusionPath square_loop(double z, double height, ExtrusionRole role) {
  return make_path(role,
                   {{90, 90, z}, {110, 90, z}, {110, 110, z}, {90, 110, z}, {90, 90, z}}, height);
}

// Two layers: a square loop and infill lines, and on top a nonplanar line rising in Z.
std::vector<LayerToolpaths> two_layers() {
  LayerToolpaths first;
  first.index = 0;
  first.z_mm = 0.3;
  first.height_mm = 0.3;
  first.paths.push_back(square_loop(0.3, 0.3, ExtrusionRole::ExternalPerimeter));
  for (int i = 0; i < 4; ++i) {
    const double y = 92.0 + 4.0 * i;
    first.paths.push_back(
        make_path(ExtrusionRole::BottomSolidInfill, {{92, y, 0.3}, {108, y, 0.3}}, 0.3));
  }
  LayerToolpaths second;
  second.index = 1;
  second.z_mm = 0.5;
  second.height_mm = 0.2;
  second.paths.push_back(square_loop(0.5, 0.2, ExtrusionRole::Perimeter));
  second.paths.push_back(
      make_path(ExtrusionRole::InternalInfill, {{92, 100, 0.5}, {108, 100, 0.5}}, 0.2));
  second.paths.push_back(make_path(ExtrusionRole::TopSolidInfill,
                                   {{92, 95, 0.35}, {100, 95, 0.42}, {108, 95, 0.5}}, 0.2));
  return {first, second};
}

PrintConfig test_config() {
  PrintConfig config;
  config.retract_length_mm = 1.0;
  config.retract_before_travel_mm = 2.0;
  config.retract_lift_mm = 0.0;
  config.disable_fan_first_layers = 1;
  return config;
}

struct Generated {
  std::string text;
  GcodeStats stats;
  ParsedGcode parsed;
};

Generated generate(const std::vector<LayerToolpaths>& layers, const PrintConfig& config) {
  std::ostringstream out;
  Generated result;
  result.stats = generate_gcode(layers, config, out);
  result.text = out.str();
  result.parsed = read_gcode_text(result.text, "generated");
  return result;
}

double extruded_filament_mm(const ParsedGcode& parsed) {
  double total = 0.0;
  for (const GcodeMove& move : parsed.moves) {
    if (move.is_extrusion && move.layer >= 0) total += move.filament_mm();
  }
  return total;
}

std::vector<std::string> lines_starting_with(const std::string& text, const std::string& prefix) {
  std::vector<std::string> found;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind(prefix, 0) == 0) found.push_back(line);
  }
  return found;
}

TEST(GcodeGenerator, MaxZOfExtrusionsIsTheTopLayerZ) {
  const Generated generated = generate(two_layers(), test_config());
  double max_z = 0.0;
  for (const GcodeMove& move : generated.parsed.moves) {
    if (move.is_extrusion) max_z = std::max(max_z, move.to.z());
  }
  EXPECT_DOUBLE_EQ(max_z, 0.5);
  EXPECT_DOUBLE_EQ(generated.stats.max_z_mm, 0.5);
  EXPECT_EQ(generated.stats.layer_count, 2);
  EXPECT_EQ(generated.parsed.layer_count, 2);
}

TEST(GcodeGenerator, FilamentOnlyGoesBackForRetractionsAndAlwaysReturns) {
  const Generated generated = generate(two_layers(), test_config());
  double pending_retraction = 0.0;
  int retractions = 0;
  for (const GcodeMove& move : generated.parsed.moves) {
    if (move.layer < 0) continue;
    if (move.is_retract) {
      EXPECT_EQ(pending_retraction, 0.0) << "retracted twice at line " << move.line;
      pending_retraction = -move.filament_mm();
      ++retractions;
    } else if (move.is_unretract) {
      EXPECT_NEAR(move.filament_mm(), pending_retraction, 1e-9) << "line " << move.line;
      pending_retraction = 0.0;
    } else if (move.is_extrusion) {
      EXPECT_EQ(pending_retraction, 0.0) << "extruding while retracted at line " << move.line;
      EXPECT_GT(move.filament_mm(), 0.0);
    }
  }
  EXPECT_GT(retractions, 1);
  EXPECT_NEAR(pending_retraction, 1.0, 1e-9) << "the print ends retracted";
}

TEST(GcodeGenerator, RelativeEGivesTheSameFilament) {
  PrintConfig relative = test_config();
  relative.use_relative_e_distances = true;
  const Generated absolute_run = generate(two_layers(), test_config());
  const Generated relative_run = generate(two_layers(), relative);
  EXPECT_NE(relative_run.text.find("M83"), std::string::npos);
  EXPECT_NEAR(extruded_filament_mm(relative_run.parsed), extruded_filament_mm(absolute_run.parsed),
              1e-4);
  EXPECT_NEAR(relative_run.stats.filament_mm, absolute_run.stats.filament_mm, 1e-4);
  EXPECT_NEAR(absolute_run.stats.filament_mm, extruded_filament_mm(absolute_run.parsed), 1e-4);
}

TEST(GcodeGenerator, ExtrudedVolumeIsLengthTimesFlowCrossSection) {
  PrintConfig config = test_config();
  config.filament_diameter_mm = 2.85;
  const double filament_area = kPi * 0.25 * 2.85 * 2.85;
  // A straight line, and a nonplanar one whose XY length counts (shells shift up a slope).
  LayerToolpaths layer;
  layer.z_mm = 2.0;
  layer.height_mm = 0.2;
  layer.paths.push_back(
      make_path(ExtrusionRole::SolidInfill, {{50, 50, 2.0}, {100, 50, 2.0}}, 0.2));
  layer.paths.push_back(make_path(ExtrusionRole::TopSolidInfill,
                                  {{50, 60, 1.0}, {70, 60, 1.5}, {90, 60, 2.0}}, 0.2));
  const Generated generated = generate({layer}, config);
  const double area = extrusion_cross_section_mm2(0.45, 0.2);
  EXPECT_NEAR(area, 0.25 * 0.2 + kPi * 0.01, 1e-12);
  const double planar_length = 50.0;
  const double nonplanar_length = 40.0;
  double planar_volume = 0.0;
  double nonplanar_volume = 0.0;
  for (const GcodeMove& move : generated.parsed.moves) {
    if (!move.is_extrusion) continue;
    (move.type == "Solid infill" ? planar_volume : nonplanar_volume) +=
        move.filament_mm() * filament_area;
  }
  EXPECT_NEAR(planar_volume / (planar_length * area), 1.0, 0.005);
  EXPECT_NEAR(nonplanar_volume / (nonplanar_length * area), 1.0, 0.0001);
}

TEST(GcodeGenerator, FlowFactorAndMultiplierScaleTheFilament) {
  LayerToolpaths layer;
  layer.z_mm = 0.2;
  layer.height_mm = 0.2;
  layer.paths.push_back(make_path(ExtrusionRole::Perimeter, {{0, 0, 0.2}, {40, 0, 0.2}}, 0.2));
  PrintConfig config = test_config();
  const double plain = generate({layer}, config).stats.filament_mm;
  layer.paths[0].flow_factor = 1.2;
  config.extrusion_multiplier = 0.9;
  EXPECT_NEAR(generate({layer}, config).stats.filament_mm, plain * 1.2 * 0.9, 1e-4);
}

TEST(GcodeGenerator, LayerCommentsAndTypesAreRight) {
  const Generated generated = generate(two_layers(), test_config());
  EXPECT_EQ(lines_starting_with(generated.text, ";LAYER_CHANGE").size(), 2u);
  const std::vector<std::string> z = lines_starting_with(generated.text, ";Z:");
  ASSERT_EQ(z.size(), 2u);
  EXPECT_EQ(z[0], ";Z:0.3");
  EXPECT_EQ(z[1], ";Z:0.5");
  EXPECT_NE(generated.text.find(";LAYER_CHANGE\n;Z:0.3\n;HEIGHT:0.3\n"), std::string::npos);
  EXPECT_NE(generated.text.find(";LAYER_CHANGE\n;Z:0.5\n;HEIGHT:0.2\n"), std::string::npos);
  const std::vector<std::string> types = lines_starting_with(generated.text, ";TYPE:");
  const std::vector<std::string> expected = {";TYPE:External perimeter", ";TYPE:Solid infill",
                                             ";TYPE:Perimeter", ";TYPE:Internal infill",
                                             ";TYPE:Top solid infill"};
  EXPECT_EQ(types, expected) << "one ;TYPE: per change of role";
  EXPECT_EQ(lines_starting_with(generated.text, ";WIDTH:0.45").size(), 1u);
  for (const GcodeMove& move : generated.parsed.moves) {
    if (!move.is_extrusion) continue;
    EXPECT_DOUBLE_EQ(move.width_mm, 0.45);
    if (move.layer == 0) EXPECT_TRUE(move.type == "External perimeter" || move.type == "Solid infill");
    if (move.layer == 1 && std::abs(move.to.z() - 0.5) > 1e-9) {
      EXPECT_EQ(move.type, "Top solid infill") << "line " << move.line;
    }
  }
}

TEST(GcodeGenerator, RetractsOnLongTravelsOnly) {
  LayerToolpaths layer;
  layer.z_mm = 0.2;
  layer.height_mm = 0.2;
  layer.paths.push_back(make_path(ExtrusionRole::Perimeter, {{0, 0, 0.2}, {10, 0, 0.2}}, 0.2));
  layer.paths.push_back(make_path(ExtrusionRole::Perimeter, {{11, 0, 0.2}, {20, 0, 0.2}}, 0.2));
  layer.paths.push_back(make_path(ExtrusionRole::Perimeter, {{60, 0, 0.2}, {70, 0, 0.2}}, 0.2));
  PrintConfig config = test_config();
  config.retract_lift_mm = 0.4;
  const Generated generated = generate({layer}, config);
  std::vector<Vec3> retracted_at;
  double highest_travel_z = 0.0;
  for (const GcodeMove& move : generated.parsed.moves) {
    if (move.layer < 0) continue;
    if (move.is_retract) retracted_at.push_back(move.to);
    if (move.is_travel) highest_travel_z = std::max(highest_travel_z, move.to.z());
  }
  ASSERT_EQ(retracted_at.size(), 2u) << "one for the 40 mm travel, one at the end";
  EXPECT_TRUE(retracted_at[0].isApprox(Vec3(20, 0, 0.2))) << retracted_at[0].transpose();
  EXPECT_NEAR(highest_travel_z, 0.6, 1e-9) << "long travels lift by retract_lift_mm";
}

TEST(GcodeGenerator, FanStaysOffForTheDisabledFirstLayers) {
  std::vector<LayerToolpaths> layers = two_layers();
  LayerToolpaths third = layers[1];
  third.index = 2;
  third.z_mm = 0.7;
  for (ExtrusionPath& path : third.paths) {
    for (Vec3& point : path.points) point.z() += 0.2;
  }
  layers.push_back(third);
  PrintConfig config = test_config();
  config.disable_fan_first_layers = 2;
  config.fan_speed_percent = 50;
  const Generated generated = generate(layers, config);
  const std::size_t fan_on = generated.text.find("\nM106 S128\n");
  ASSERT_NE(fan_on, std::string::npos);
  const std::size_t fan_off = generated.text.find("\nM107\n");
  const std::size_t third_layer = generated.text.find(";Z:0.7");
  EXPECT_LT(fan_off, generated.text.find(";LAYER_CHANGE"));
  EXPECT_GT(fan_on, third_layer);
  EXPECT_EQ(lines_starting_with(generated.text, "M106").size(), 1u);
}

TEST(GcodeGenerator, HeatsAndChangesTemperatureAfterTheFirstLayer) {
  PrintConfig config = test_config();
  config.first_layer_temperature_c = 215;
  config.temperature_c = 205;
  config.first_layer_bed_temperature_c = 65;
  config.bed_temperature_c = 60;
  const Generated generated = generate(two_layers(), config);
  const std::string& text = generated.text;
  // The default start G-code does not heat, so the generator waits for both heaters first.
  EXPECT_LT(text.find("M190 S65"), text.find("G28"));
  EXPECT_LT(text.find("M109 S215"), text.find("G28"));
  const std::size_t second_layer = text.find(";Z:0.5");
  EXPECT_GT(text.find("M104 S205"), second_layer);
  EXPECT_GT(text.find("M140 S60"), second_layer);

  config.start_gcode = "M140 S{first_layer_bed_temperature_c}\nM109 S{first_layer_temperature_c}\nG28\n";
  const Generated templated = generate(two_layers(), config);
  EXPECT_EQ(lines_starting_with(templated.text, "M190").size(), 0u);
  EXPECT_EQ(lines_starting_with(templated.text, "M109").size(), 1u);
  EXPECT_NE(templated.text.find("M140 S65\nM109 S215\nG28\n"), std::string::npos);
}

TEST(GcodeGenerator, FirstLayerPrintsAtFirstLayerSpeed) {
  PrintConfig config = test_config();
  const Generated generated = generate(two_layers(), config);
  for (const GcodeMove& move : generated.parsed.moves) {
    if (!move.is_extrusion) continue;
    if (move.layer == 0) EXPECT_DOUBLE_EQ(move.feedrate_mm_s, config.first_layer_speed_mm_s);
    if (move.layer == 1 && move.type == "Perimeter") {
      EXPECT_DOUBLE_EQ(move.feedrate_mm_s, config.perimeter_speed_mm_s);
    }
  }
}

TEST(GcodeGenerator, IdenticalInputGivesIdenticalBytes) {
  const Generated once = generate(two_layers(), test_config());
  const Generated twice = generate(two_layers(), test_config());
  EXPECT_EQ(once.text, twice.text);
  EXPECT_EQ(once.stats.line_count, twice.stats.line_count);
  std::size_t lines = 0;
  for (char c : once.text) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(once.stats.line_count, lines);
}

TEST(GcodeGenerator, FooterHasTimeAndFilament) {
  const Generated generated = generate(two_layers(), test_config());
  EXPECT_NE(generated.text.find("; estimated printing time (normal mode) = " +
                                format_duration(generated.stats.estimated_time_s) + "\n"),
            std::string::npos);
  EXPECT_NE(generated.text.find("; filament used [mm] = "), std::string::npos);
  EXPECT_NE(generated.text.find("; filament used [cm3] = "), std::string::npos);
  EXPECT_NE(generated.text.find("; layer_height_mm = 0.2\n"), std::string::npos);
  EXPECT_GT(generated.stats.filament_g, 0.0);
  // The reader sees the moves the generator timed (the default end G-code does not move).
  const double reread =
      estimate_print_time_s(generated.parsed.moves, motion_limits_from(test_config()));
  EXPECT_NEAR(reread, generated.stats.estimated_time_s, 1e-6);
}

TEST(GcodeGenerator, UnknownPlaceholderIsAnInputError) {
  PrintConfig config = test_config();
  config.start_gcode = "G28\nM104 S{first_layer_temprature_c}\n";
  std::ostringstream out;
  try {
    generate_gcode(two_layers(), config, out);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("start_gcode line 2: unknown placeholder '{first_layer_temprature_c}'"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("did you mean '{first_layer_temperature_c}'"), std::string::npos)
        << message;
  }
  config.start_gcode = "M104 S{temperature_c\n";
  EXPECT_THROW(generate_gcode(two_layers(), config, out), InputError);
}

TEST(GcodeGenerator, ShippedProfilesGiveGcodeTheReaderAccepts) {
  for (const char* name : {"ultimaker2", "generic_marlin"}) {
    SCOPED_TRACE(name);
    const PrintConfig config = load_profile(
        resolve_profile_path(name, std::string(NPS_SOURCE_DIR) + "/config/printers"));
    Generated generated;
    ASSERT_NO_THROW(generated = generate(two_layers(), config));
    EXPECT_EQ(generated.parsed.layer_count, 2);
    EXPECT_NE(generated.text.find("M109 S" + std::to_string(config.first_layer_temperature_c)),
              std::string::npos);
    EXPECT_EQ(generated.text.find('{'), std::string::npos) << "a placeholder was left";
    EXPECT_GT(generated.stats.estimated_time_s, 0.0);
  }
}

TEST(GcodeGenerator, CancellationStopsWithCancelled) {
  std::ostringstream out;
  int calls = 0;
  const ProgressCallback stop_at_second_layer = [&calls](const Progress& progress) {
    EXPECT_EQ(progress.stage, "gcode");
    return ++calls < 2;
  };
  EXPECT_THROW(generate_gcode(two_layers(), test_config(), out, stop_at_second_layer), Cancelled);
}

}  // namespace
}  // namespace nps
