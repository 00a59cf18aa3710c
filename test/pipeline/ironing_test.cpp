// Tests of ironing: its moves lie on the top surfaces (flat, and nonplanar along the surface),
// with their little flow, after what they iron; topmost leaves what lies under the part alone.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "support/mesh_models.hpp"
#include "reachability/sliced_part.hpp"

namespace nps {
namespace {

constexpr double kPi = 3.14159265358979323846;

PrintConfig ironing_config(IroningType type) {
  PrintConfig config;
  config.nonplanar_layers = false;
  config.collision_model = CollisionModel::Cone;
  config.skirts = 0;
  config.start_gcode = "";
  config.ironing = type;
  config.ironing_spacing_mm = 0.1;
  config.ironing_flow_percent = 15.0;
  return config;
}

struct Printed {
  SliceResult result;
  ParsedGcode gcode;
};

Printed print(const TriangleMesh& mesh, const PrintConfig& config) {
  const Slicer slicer(config);
  Printed printed;
  printed.result = slicer.plan(mesh);
  std::ostringstream out;
  check::write_checked_gcode(slicer, printed.result, out);
  printed.gcode = read_gcode_text(out.str(), "ironing");
  return printed;
}

std::vector<GcodeMove> ironing_moves(const ParsedGcode& gcode) {
  std::vector<GcodeMove> moves;
  for (const GcodeMove& m : gcode.moves) {
    if (m.is_extrusion && m.type == "Ironing") moves.push_back(m);
  }
  return moves;
}

// Filament per mm of XY travel that ironing at 'flow' and 'spacing' over a layer of 'height' needs.
double ironing_filament_per_mm(const PrintConfig& c, double height_mm) {
  const double filament_area = kPi * 0.25 * c.filament_diameter_mm * c.filament_diameter_mm;
  return c.ironing_flow_percent / 100.0 * c.ironing_spacing_mm * height_mm / filament_area;
}

TEST(Ironing, FlatTopIsIronedOnItsSurfaceWithLittleFlowAfterItsTopFill) {
  const PrintConfig config = ironing_config(IroningType::Top);
  const Printed printed = print(models::make_box(Vec3(20, 20, 4)), config);
  const std::vector<GcodeMove> ironing = ironing_moves(printed.gcode);
  ASSERT_FALSE(ironing.empty());
  const double top_z = printed.result.part_bounds.max.z();
  const double top_height = printed.result.layers.back().height_mm();
  double length_mm = 0.0, filament_mm = 0.0;
  for (const GcodeMove& m : ironing) {
    EXPECT_NEAR(m.to.z(), top_z, 1e-3) << "ironing below the top at " << m.to.transpose();
    // On the 20 mm box centred on the bed, inside its two perimeters.
    EXPECT_GT(std::min({m.to.x() - 90.0, 110.0 - m.to.x(), m.to.y() - 90.0, 110.0 - m.to.y()}), 0.8)
        << m.to.transpose();
    length_mm += (m.to - m.from).head<2>().norm();
    filament_mm += m.filament_mm();
  }
  // Over all of it: E is written to 5 decimals, a short move's share is rounded.
  EXPECT_NEAR(filament_mm / length_mm, ironing_filament_per_mm(config, top_height),
              0.01 * ironing_filament_per_mm(config, top_height));
  // The whole top inside the perimeters (about 18.3 x 18.3 mm) is ironed, line by line.
  const double ironed_mm2 = length_mm * config.ironing_spacing_mm;
  EXPECT_GT(ironed_mm2, 0.8 * 18.3 * 18.3);
  EXPECT_LT(ironed_mm2, 1.05 * 18.3 * 18.3);
  // Ironing comes last: after it nothing else is extruded, and before it the top fill.
  bool ironing_started = false;
  for (const GcodeMove& m : printed.gcode.moves) {
    if (!m.is_extrusion) continue;
    if (m.type == "Ironing") ironing_started = true;
    else EXPECT_FALSE(ironing_started) << m.type << " printed after the ironing";
  }
  EXPECT_TRUE(ironing_moves(print(models::make_box(Vec3(20, 20, 4)), ironing_config(IroningType::Off)).gcode).empty());
}

TEST(Ironing, TopmostLeavesTheTopsUnderAnOverhangAlone) {
  // A cap block 30 mm wide; a roof on a post reaches 8 mm back over its x = 30 side.
  const TriangleMesh part = models::make_dome_under_roof(60.0, 30.0, 4.0, 30, 6.0, 8.0, 3.0, 2.0);
  auto ironed_under_roof = [&](IroningType type, bool& roof_ironed) {
    const Printed printed = print(part, ironing_config(type));
    const Vec3 origin = printed.result.part_bounds.min;
    const double roof_bottom = printed.result.part_bounds.max.z() - 2.0;
    int under = 0;
    roof_ironed = false;
    for (const GcodeMove& m : ironing_moves(printed.gcode)) {
      const double x = m.to.x() - origin.x(), y = m.to.y() - origin.y();
      if (m.to.z() > roof_bottom) roof_ironed = true;
      else if (x > 30.0 - 8.0 + 0.5 && x < 30.0 && std::abs(y - 15.0) < 2.0) ++under;
    }
    return under;
  };
  bool roof_ironed = false;
  EXPECT_GT(ironed_under_roof(IroningType::Top, roof_ironed), 0) << "top irons the cap under the roof too";
  EXPECT_TRUE(roof_ironed);
  EXPECT_EQ(ironed_under_roof(IroningType::Topmost, roof_ironed), 0);
  EXPECT_TRUE(roof_ironed) << "the roof's top has nothing above it";
}

TEST(Ironing, NonplanarTopIsIronedAlongTheSurfaceOverItsShellOnly) {
  PrintConfig config = ironing_config(IroningType::Top);
  config.nonplanar_layers = true;
  const double radius = 60.0, size = 30.0, base = 4.0;
  const Printed printed = print(models::make_sphere_cap_block(radius, size, base, 30), config);
  const Vec3 origin = printed.result.part_bounds.min;
  const double corner = std::sqrt(radius * radius - 2.0 * 0.25 * size * size);
  auto surface_z = [&](double x, double y) {
    const double dx = x - origin.x() - 0.5 * size, dy = y - origin.y() - 0.5 * size;
    return base + std::sqrt(radius * radius - dx * dx - dy * dy) - corner;
  };
  // The top shell's own lines, on a 1 mm grid, to tell where the shell is.
  std::map<std::pair<long, long>, std::vector<Vec3>> shell_points;
  for (const GcodeMove& m : printed.gcode.moves) {
    if (m.is_extrusion && m.type == "Top solid infill" && std::abs(m.to.z() - surface_z(m.to.x(), m.to.y())) < 0.01) {
      shell_points[{std::lround(m.to.x()), std::lround(m.to.y())}].push_back(m.to);
    }
  }
  ASSERT_FALSE(shell_points.empty()) << "no nonplanar top shell";
  const std::vector<GcodeMove> ironing = ironing_moves(printed.gcode);
  ASSERT_FALSE(ironing.empty());
  double lowest = INFINITY, highest = -INFINITY, length_mm = 0.0, filament_mm = 0.0;
  for (const GcodeMove& m : ironing) {
    EXPECT_NEAR(m.to.z(), surface_z(m.to.x(), m.to.y()), 0.01) << "ironing off the surface at " << m.to.transpose();
    lowest = std::min(lowest, m.to.z());
    highest = std::max(highest, m.to.z());
    double nearest = INFINITY;
    for (long dx = -1; dx <= 1; ++dx) {
      for (long dy = -1; dy <= 1; ++dy) {
        const auto cell = shell_points.find({std::lround(m.to.x()) + dx, std::lround(m.to.y()) + dy});
        if (cell == shell_points.end()) continue;
        for (const Vec3& p : cell->second) nearest = std::min(nearest, (p - m.to).head<2>().norm());
      }
    }
    EXPECT_LT(nearest, 0.6) << "ironing away from the top shell at " << m.to.transpose();
    length_mm += (m.to - m.from).head<2>().norm();
    filament_mm += m.filament_mm();
  }
  // The flow of a layer's ironing, by the horizontal length as every shell line extrudes.
  const double expected = ironing_filament_per_mm(config, config.layer_height_mm);
  EXPECT_NEAR(filament_mm / length_mm, expected, 0.01 * expected);
  EXPECT_GT(highest - lowest, 1.0) << "the ironing should climb the cap, not stay flat";
}

}  // namespace
}  // namespace nps
