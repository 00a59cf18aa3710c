// End-to-end tests of the planar pipeline: slice generated meshes, read the G-code back, check it.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "support/input_error_expectation.hpp"
#include "support/mesh_models.hpp"
#include "reachability/sliced_part.hpp"

namespace nps {
namespace {

PrintConfig test_config() {
  PrintConfig c;  // generic Marlin defaults: 0.2 mm layers, 0.3 first, 2 perimeters, 20 %
  c.skirts = 1;
  c.nonplanar_layers = false;  // these are the planar pipeline's properties
  return c;
}

struct Sliced {
  SliceResult result;
  std::string gcode;
  ParsedGcode parsed;
};

Sliced slice(const TriangleMesh& mesh, const PrintConfig& config) {
  Sliced s;
  Slicer slicer(config);
  s.result = slicer.plan(mesh);
  std::ostringstream out;
  check::write_checked_gcode(slicer, s.result, out);
  s.gcode = out.str();
  s.parsed = read_gcode_text(s.gcode);
  return s;
}

double filament_area(const PrintConfig& c) { return M_PI * std::pow(c.filament_diameter_mm / 2, 2); }

// Planar tops end at the part's height; Z contouring puts the top paths onto the model's top,
// which under a pole or beside a sloped edge lies below it, never above, and within the top
// layer's half.
TEST(Pipeline, MaximumZOfTheGcodeEqualsThePartHeight) {
  for (const TriangleMesh& mesh : {models::make_box(Vec3(20, 20, 20)), models::make_quarter_sphere(40.0, 3800),
                                   models::make_tilted_box(40.0, 10.0, 5.0)}) {
    for (bool contoured : {false, true}) {
      SCOPED_TRACE(contoured ? "contoured" : "planar");
      PrintConfig config = test_config();
      config.z_contouring = contoured;
      const Sliced s = slice(mesh, config);
      double max_z = 0.0;
      for (const GcodeMove& m : s.parsed.moves) {
        if (m.is_extrusion) max_z = std::max(max_z, m.to.z());
      }
      const double part_top = s.result.part_bounds.max.z();
      if (contoured) {
        EXPECT_LE(max_z, part_top + 1e-3);
        EXPECT_GE(max_z, part_top - 0.5 * config.layer_height_mm);
      } else {
        EXPECT_NEAR(max_z, part_top, 1e-3);
      }
      EXPECT_EQ(s.parsed.layer_count, static_cast<int>(s.result.layers.size()));
    }
  }
}

TEST(Pipeline, ExtrusionNeverLosesFilamentInAbsoluteMode) {
  const Sliced s = slice(models::make_quarter_sphere(40.0, 3800), test_config());
  double last_e = -INFINITY;
  int extrusions = 0;
  for (const GcodeMove& m : s.parsed.moves) {
    if (!m.is_extrusion) continue;
    ++extrusions;
    ASSERT_GE(m.e_to, m.e_from) << "line " << m.line;
    // After a retraction, the unretract brings E back before the next extrusion.
    ASSERT_GE(m.e_from, last_e - 1e-9) << "line " << m.line << ": extrusion starts below the last E";
    last_e = m.e_to;
  }
  EXPECT_GT(extrusions, 1000);
  EXPECT_NE(s.gcode.find("M82"), std::string::npos) << "absolute E by default";
}

TEST(Pipeline, EveryExtrusionPointIsWithinHalfALineWidthOfItsSlice) {
  const PrintConfig config = test_config();
  const Sliced s = slice(models::make_cylinder(15.0, 5.0, 8.0, 180), config);
  std::map<int, ExPolygons> grown;
  for (std::size_t i = 0; i < s.result.slices.size(); ++i) {
    grown[static_cast<int>(i)] = offset_ex(s.result.slices[i], scaled(config.extrusion_width_mm / 2 + 0.001));
  }
  int checked = 0;
  for (const GcodeMove& m : s.parsed.moves) {
    if (!m.is_extrusion || m.type == "Skirt/Brim") continue;
    ASSERT_TRUE(grown.count(m.layer)) << "layer " << m.layer;
    for (const Vec3& p : {m.from, m.to}) {
      ASSERT_TRUE(contains(grown[m.layer], scaled_point(p.x(), p.y())))
          << "line " << m.line << " at (" << p.x() << ", " << p.y() << ") is off its slice";
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(Pipeline, SolidLayersExtrudeTheirAreaTimesTheirHeight) {
  PrintConfig config = test_config();
  config.skirts = 0;
  const Sliced s = slice(models::make_box(Vec3(20, 20, 10)), config);
  std::map<int, double> volume;
  for (const GcodeMove& m : s.parsed.moves) {
    if (m.is_extrusion) volume[m.layer] += m.filament_mm() * filament_area(config);
  }
  // Bottom shells (layers 0..2) and top shells (the last three) are solid.
  const int n = static_cast<int>(s.result.layers.size());
  for (int layer : {0, 1, 2, n - 3, n - 2, n - 1}) {
    const double expected = 400.0 * s.result.layers[static_cast<std::size_t>(layer)].height_mm();
    EXPECT_NEAR(volume[layer], expected, 0.03 * expected) << "layer " << layer;
  }
  // A sparse layer takes far less.
  EXPECT_LT(volume[n / 2], 0.6 * 400.0 * 0.2);
}

TEST(Pipeline, CubeHasBottomAndTopShellsAndSparseInfillBetween) {
  const Sliced s = slice(models::make_box(Vec3(20, 20, 20)), test_config());
  std::map<int, std::map<std::string, int>> types;
  for (const GcodeMove& m : s.parsed.moves) {
    if (m.is_extrusion) ++types[m.layer][m.type];
  }
  const int n = static_cast<int>(s.result.layers.size());
  EXPECT_GT(types[0]["Solid infill"], 0) << "the first layer is a bottom";
  EXPECT_GT(types[n - 1]["Top solid infill"], 0);
  EXPECT_GT(types[n - 3]["Solid infill"], 0) << "shells under the top";
  EXPECT_GT(types[n / 2]["Internal infill"], 0);
  EXPECT_EQ(types[n / 2]["Solid infill"], 0);
  EXPECT_GT(types[n / 2]["External perimeter"], 0);
  EXPECT_GT(types[n / 2]["Perimeter"], 0);
  EXPECT_GT(types[0]["Skirt/Brim"], 0);
  EXPECT_EQ(types[1]["Skirt/Brim"], 0);
}

TEST(Pipeline, IdenticalInputGivesIdenticalBytes) {
  const TriangleMesh mesh = models::make_quarter_sphere(40.0, 3800);
  EXPECT_EQ(slice(mesh, test_config()).gcode, slice(mesh, test_config()).gcode);
}

TEST(Pipeline, EveryThesisModelSlices) {
  std::vector<TriangleMesh> meshes = {models::make_tilted_box(40.0, 10.0, 5.0),
                                      models::make_sphere_cap_block(220.0, 50.0, 5.0, 40),
                                      models::make_sincos_waves(40.0, 4.0, 10.0, 20.0, 80)};
  for (double angle : {5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0}) meshes.push_back(models::make_ramp(angle, 30.0, 20.0, 2.0));
  for (const TriangleMesh& mesh : meshes) {
    const Sliced s = slice(mesh, test_config());
    EXPECT_GT(s.result.layers.size(), 10u);
    EXPECT_GT(s.result.gcode.filament_mm, 0.0);
    EXPECT_GT(s.result.gcode.estimated_time_s, 0.0);
  }
}

TEST(Pipeline, BrimTouchesTheFirstLayer) {
  PrintConfig config = test_config();
  config.brim_width_mm = 4.0;
  const Sliced s = slice(models::make_box(Vec3(20, 20, 5)), config);
  const ExPolygons part = s.result.slices[0];
  double nearest = INFINITY;
  for (const GcodeMove& m : s.parsed.moves) {
    const Vec3 middle = (m.from + m.to) / 2;  // loop corners are mitered; edges are exact
    if (m.is_extrusion && m.type == "Skirt/Brim" && !contains(part, scaled_point(middle.x(), middle.y()))) {
      nearest = std::min(nearest, distance_to_boundary(part, scaled_point(middle.x(), middle.y())) / kUnitsPerMm);
    }
  }
  EXPECT_NEAR(nearest, config.extrusion_width_mm / 2, 0.05);
}

TEST(Pipeline, PartLargerThanTheBedIsRefused) {
  PrintConfig config = test_config();
  Slicer slicer(config);
  EXPECT_TRUE(testing::throws_input_error([&] { slicer.plan(models::make_box(Vec3(250, 20, 10))); },
                                          {"outside the bed", "bed_size_mm"}));
}

TEST(Pipeline, ImpossibleOptionsAreRefusedBeforeSlicing) {
  PrintConfig config = test_config();
  config.layer_height_mm = 0.6;  // above the 0.4 mm nozzle
  EXPECT_TRUE(testing::throws_input_error([&] { Slicer slicer(config); }, {"layer_height_mm"}));
}

TEST(Pipeline, CancellingStopsTheJob) {
  Slicer slicer(test_config());
  int calls = 0;
  EXPECT_THROW(slicer.plan(models::make_box(Vec3(20, 20, 20)),
                           [&](const Progress&) { return ++calls < 3; }),
               Cancelled);
}

}  // namespace
}  // namespace nps
