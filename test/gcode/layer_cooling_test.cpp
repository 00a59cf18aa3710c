// Tests of cooling: short layers stretched to min_layer_time_s, the fan following the layer time.
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "nonplanar_slicer/gcode/gcode_generator.hpp"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/gcode/print_time_estimator.hpp"

namespace nps {
namespace {

// A layer of 'loops' concentric square loops around (100, 100), the outermost 'side' mm wide,
// printed at z; with a 20 mm/s speed a 10 mm loop takes about 2 s.
LayerToolpaths square_layer(int index, double z, double side, int loops) {
  LayerToolpaths layer;
  layer.index = index;
  layer.z_mm = z;
  layer.height_mm = 0.2;
  for (int k = 0; k < loops; ++k) {
    const double h = 0.5 * side - 0.45 * k;
    ExtrusionPath path;
    path.role = ExtrusionRole::Perimeter;
    path.height_mm = 0.2;
    path.closed = true;
    path.points = {{100 - h, 100 - h, z}, {100 + h, 100 - h, z}, {100 + h, 100 + h, z}, {100 - h, 100 + h, z},
                   {100 - h, 100 - h, z}};
    layer.paths.push_back(path);
  }
  return layer;
}

PrintConfig cooling_config() {
  PrintConfig config;
  config.start_gcode = "";
  config.end_gcode = "";  // its M107 would hide the fan of the last layer
  config.perimeter_speed_mm_s = 20.0;
  config.first_layer_speed_mm_s = 20.0;
  config.disable_fan_first_layers = 0;
  return config;
}

struct Printed {
  std::string text;
  GcodeStats stats;
  std::vector<double> layer_times_s;  // from the G-code read back
  std::vector<double> min_extrusion_speed_mm_s;
  std::vector<int> fan_pwm;  // the fan in force at the end of each layer
};

Printed print(const std::vector<LayerToolpaths>& layers, const PrintConfig& config) {
  Printed printed;
  std::ostringstream out;
  printed.stats = generate_gcode(layers, config, out);
  printed.text = out.str();
  const ParsedGcode parsed = read_gcode_text(printed.text, "cooling test");
  const std::vector<double> times = estimate_move_times_s(parsed.moves, motion_limits_from(config));
  printed.layer_times_s.assign(layers.size(), 0.0);
  printed.min_extrusion_speed_mm_s.assign(layers.size(), 1e9);
  for (std::size_t i = 0; i < parsed.moves.size(); ++i) {
    const GcodeMove& move = parsed.moves[i];
    if (move.layer < 0) continue;
    printed.layer_times_s.at(static_cast<std::size_t>(move.layer)) += times[i];
    if (move.is_extrusion) {
      double& slowest = printed.min_extrusion_speed_mm_s.at(static_cast<std::size_t>(move.layer));
      slowest = std::min(slowest, move.feedrate_mm_s);
    }
  }
  // The fan by text: M106 S<pwm> / M107 lines, per ;LAYER_CHANGE.
  std::istringstream lines(printed.text);
  std::string line;
  int layer = -1, pwm = 0;
  while (std::getline(lines, line)) {
    if (line == ";LAYER_CHANGE") {
      if (layer >= 0) printed.fan_pwm.push_back(pwm);
      ++layer;
    } else if (line.rfind("M106 S", 0) == 0) {
      pwm = std::stoi(line.substr(6));
    } else if (line.rfind("M107", 0) == 0) {
      pwm = 0;
    }
  }
  printed.fan_pwm.push_back(pwm);
  return printed;
}

TEST(LayerCooling, ShortLayersAreStretchedToTheMinimumLayerTime) {
  // Layer 0 and 2: one 10 mm loop (about 2 s); layer 1: 12 loops of up to 40 mm (over 20 s).
  const std::vector<LayerToolpaths> layers = {square_layer(0, 0.2, 10, 1), square_layer(1, 0.4, 40, 12),
                                              square_layer(2, 0.6, 10, 1)};
  PrintConfig config = cooling_config();
  const Printed plain = print(layers, config);
  ASSERT_LT(plain.layer_times_s[0], 4.0);
  ASSERT_GT(plain.layer_times_s[1], 15.0);
  config.min_layer_time_s = 8.0;
  config.min_print_speed_mm_s = 1.0;
  const Printed cooled = print(layers, config);
  for (int layer : {0, 2}) {
    EXPECT_GE(cooled.layer_times_s[layer], 8.0 * 0.995) << "layer " << layer;
    EXPECT_LE(cooled.layer_times_s[layer], 8.0 * 1.03) << "layer " << layer << " slowed more than needed";
  }
  EXPECT_NEAR(cooled.layer_times_s[1], plain.layer_times_s[1], 1e-9) << "a long layer keeps its speed";
  // The estimate in the footer is the slowed program.
  double total = 0.0;
  for (double t : cooled.layer_times_s) total += t;
  EXPECT_NEAR(cooled.stats.estimated_time_s, total, 0.01);
  EXPECT_GT(cooled.stats.estimated_time_s, plain.stats.estimated_time_s + 2 * (8.0 - plain.layer_times_s[0]) - 0.5);
}

TEST(LayerCooling, NoExtrusionIsSlowedBelowTheMinimumPrintSpeed) {
  const std::vector<LayerToolpaths> layers = {square_layer(0, 0.2, 10, 1), square_layer(1, 0.4, 10, 1)};
  PrintConfig config = cooling_config();
  config.min_layer_time_s = 60.0;  // out of reach at 12 mm/s
  config.min_print_speed_mm_s = 12.0;
  const Printed cooled = print(layers, config);
  for (std::size_t layer = 0; layer < layers.size(); ++layer) {
    EXPECT_GE(cooled.min_extrusion_speed_mm_s[layer], 12.0 - 1.0 / 60.0) << "layer " << layer;
    EXPECT_LE(cooled.min_extrusion_speed_mm_s[layer], 12.0 + 1.0 / 60.0) << "layer " << layer << " not slowed to the minimum";
    EXPECT_LT(cooled.layer_times_s[layer], 60.0);
  }
}

TEST(LayerCooling, ANonplanarShellCountsAsPartOfTheLayerItIsPrintedIn) {
  // Layer 1 ends with a shell path that climbs (as shells homed there are appended).
  std::vector<LayerToolpaths> layers = {square_layer(0, 0.2, 10, 1), square_layer(1, 0.4, 10, 1)};
  ExtrusionPath shell;
  shell.role = ExtrusionRole::TopSolidInfill;
  shell.nonplanar = true;
  shell.surface_id = 0;
  shell.height_mm = 0.2;
  for (int i = 0; i <= 20; ++i) shell.points.emplace_back(95.0 + 0.5 * i, 102.0, 0.3 + 0.005 * i);
  layers[1].paths.push_back(shell);
  PrintConfig config = cooling_config();
  config.min_layer_time_s = 8.0;
  config.min_print_speed_mm_s = 1.0;
  const Printed cooled = print(layers, config);
  // The shell is slowed with its layer, and the layer with its shell takes the minimum, not more.
  EXPECT_GE(cooled.layer_times_s[1], 8.0 * 0.995);
  EXPECT_LE(cooled.layer_times_s[1], 8.0 * 1.03);
}

TEST(LayerCooling, TheFanRisesAsTheLayerTimeFalls) {
  // Layers of about 2 s, 10 s and over 20 s before any slow-down.
  const std::vector<LayerToolpaths> layers = {square_layer(0, 0.2, 40, 12), square_layer(1, 0.4, 25, 2),
                                              square_layer(2, 0.6, 10, 1)};
  PrintConfig config = cooling_config();
  const Printed plain = print(layers, config);
  config.fan_speed_percent = 20;
  config.max_fan_speed_percent = 100;
  config.fan_below_layer_time_s = 15.0;
  config.min_layer_time_s = 5.0;
  const Printed cooled = print(layers, config);
  for (std::size_t layer = 0; layer < layers.size(); ++layer) {
    const double t = plain.layer_times_s[layer];
    double percent = 20.0;
    if (t <= 5.0) {
      percent = 100.0;
    } else if (t < 15.0) {
      percent = 20.0 + (15.0 - t) / (15.0 - 5.0) * 80.0;
    }
    EXPECT_NEAR(cooled.fan_pwm[layer], percent * 2.55, 3.0) << "layer " << layer << " takes " << t << " s";
  }
  ASSERT_GT(plain.layer_times_s[0], 15.0);
  ASSERT_GT(plain.layer_times_s[1], 5.0);
  ASSERT_LT(plain.layer_times_s[1], 15.0);
}

TEST(LayerCooling, TheFanStaysOffOnTheFirstLayers) {
  std::vector<LayerToolpaths> layers;
  for (int i = 0; i < 4; ++i) layers.push_back(square_layer(i, 0.2 * (i + 1), 10, 1));
  PrintConfig config = cooling_config();
  config.disable_fan_first_layers = 2;
  config.fan_below_layer_time_s = 30.0;
  config.min_layer_time_s = 5.0;
  const Printed cooled = print(layers, config);
  EXPECT_EQ(cooled.fan_pwm[0], 0);
  EXPECT_EQ(cooled.fan_pwm[1], 0);
  EXPECT_EQ(cooled.fan_pwm[2], 255);
  EXPECT_EQ(cooled.fan_pwm[3], 255);
}

}  // namespace
}  // namespace nps
