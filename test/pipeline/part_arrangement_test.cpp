// Tests of several parts in one job: arranged or placed, refused when they overlap or leave the
// bed, printed together layer by layer (judged on the G-code read back).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "nonplanar_slicer/pipeline/part_arrangement.hpp"
#include "support/input_error_expectation.hpp"
#include "support/mesh_models.hpp"
#include "support/temp_folder.hpp"
#include "reachability/sliced_part.hpp"

namespace nps {
namespace {

PrintConfig planar_config() {
  PrintConfig config;
  config.nonplanar_layers = false;
  config.skirts = 0;
  return config;
}

JobPart box_part(const std::string& name, const Vec3& size) {
  JobPart part;
  part.name = name;
  part.mesh = models::make_box(size);
  return part;
}

JobPart placed(JobPart part, double x, double y) {
  part.placement.center_on_bed = false;
  part.placement.translation_mm = Vec3(x, y, 0.0);
  return part;
}

struct Printed {
  SliceResult result;
  ParsedGcode gcode;
};

Printed print_parts(std::vector<JobPart> parts, const PrintConfig& config) {
  const Slicer slicer(config_for_arranged_mesh(config));
  Printed printed;
  printed.result = slicer.plan(arrange_parts(std::move(parts), config).mesh);
  std::ostringstream out;
  check::write_checked_gcode(slicer, printed.result, out);
  printed.gcode = read_gcode_text(out.str(), "parts");
  return printed;
}

TEST(PartArrangement, TwoArrangedPartsPrintTogetherLayerByLayerSideBySide) {
  PrintConfig config = planar_config();
  config.part_spacing_mm = 8.0;
  const Printed printed =
      print_parts({box_part("tall", Vec3(20, 10, 5)), box_part("low", Vec3(12, 16, 3))}, config);
  // The extrusions fall into two groups along x, with the spacing between them.
  std::vector<double> xs;
  for (const GcodeMove& m : printed.gcode.moves) {
    if (m.is_extrusion) xs.push_back(m.to.x());
  }
  ASSERT_FALSE(xs.empty());
  std::sort(xs.begin(), xs.end());
  std::size_t split = 0;
  for (std::size_t i = 1; i < xs.size(); ++i) {
    if (xs[i] - xs[i - 1] > xs[split + 1] - xs[split] || split == 0) split = i - 1;
  }
  const double gap = xs[split + 1] - xs[split];
  // Line centres sit half a line inside each part: the gap is the spacing plus a line width.
  EXPECT_NEAR(gap, 8.0 + 0.45, 0.1);
  EXPECT_NEAR(xs[split] - xs.front(), 20.0 - 0.45, 0.1) << "the first part is 20 mm wide";
  EXPECT_NEAR(xs.back() - xs[split + 1], 12.0 - 0.45, 0.1) << "the second part is 12 mm wide";
  // Both centred on the bed as a group.
  EXPECT_NEAR(0.5 * (xs.front() + xs.back()), 100.0, 0.1);
  const double boundary = 0.5 * (xs[split] + xs[split + 1]);
  // One layer stack for both: the layers of the tall part, each of the low part's heights
  // printing both parts, and Z never going back down.
  EXPECT_EQ(printed.result.layers.size(), plan_layers(5.0, config.first_layer_height_mm, config.layer_height_mm).size());
  std::map<int, std::array<bool, 2>> parts_in_layer;
  std::map<int, double> layer_z;
  for (const GcodeMove& m : printed.gcode.moves) {
    if (!m.is_extrusion) continue;
    parts_in_layer[m.layer][m.to.x() < boundary ? 0 : 1] = true;
    layer_z[m.layer] = m.to.z();
  }
  double previous_z = 0.0;
  for (const auto& [layer, z] : layer_z) {
    EXPECT_GT(z, previous_z) << "layer " << layer;
    previous_z = z;
    EXPECT_TRUE(parts_in_layer[layer][0]) << "the tall part is missing at z = " << z;
    EXPECT_EQ(parts_in_layer[layer][1], z < 3.0 + 1e-6) << "the low part at z = " << z;
  }
}

TEST(PartArrangement, OverlappingPartsAreRefusedNamingBoth) {
  EXPECT_TRUE(testing::throws_input_error(
      [] { arrange_parts({placed(box_part("left.stl", Vec3(20, 20, 5)), 50, 50),
                          placed(box_part("right.stl", Vec3(20, 20, 5)), 65, 55)}, planar_config()); },
      {"'left.stl'", "'right.stl'", "overlap", "75.00 mm2"}));
}

TEST(PartArrangement, APartOffTheBedIsRefusedNamingIt) {
  EXPECT_TRUE(testing::throws_input_error(
      [] { arrange_parts({box_part("fine.stl", Vec3(20, 20, 5)), placed(box_part("far.stl", Vec3(20, 20, 5)), 190, 10)},
                         planar_config()); },
      {"'far.stl'", "outside the bed", "bed_size_mm"}));
}

TEST(PartArrangement, PartsTooManyForTheBedAreRefused) {
  std::vector<JobPart> parts;
  for (int i = 0; i < 12; ++i) parts.push_back(box_part("box " + std::to_string(i), Vec3(50, 50, 5)));
  EXPECT_TRUE(testing::throws_input_error([&] { arrange_parts(parts, planar_config()); },
                                          {"12 parts", "bed_size_mm"}));
}

// Overlap is judged on the cross-sections, not the boxes: a part inside another's hole is fine.
TEST(PartArrangement, APartInsideAnothersHoleIsAccepted) {
  JobPart ring;
  ring.name = "ring";
  ring.mesh = models::make_cylinder(20.0, 10.0, 4.0, 64);
  const Printed printed = print_parts({placed(ring, 80, 80), placed(box_part("core", Vec3(6, 6, 6)), 97, 97)},
                                      planar_config());
  bool core_printed_above_ring = false;
  for (const GcodeMove& m : printed.gcode.moves) {
    if (m.is_extrusion && m.to.z() > 4.5) {
      core_printed_above_ring = true;
      EXPECT_NEAR(m.to.x(), 100.0, 3.0);
      EXPECT_NEAR(m.to.y(), 100.0, 3.0);
    }
  }
  EXPECT_TRUE(core_printed_above_ring);
}

std::pair<int, std::string> run_cli(const std::string& arguments) {
  const std::string command = std::string(NPS_CLI) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  std::size_t n;
  while (pipe && (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), n);
  const int status = pipe ? pclose(pipe) : -1;
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 0) check::expect_cli_print_order(arguments);
  return {code, output};
}

TEST(PartArrangement, TheCliTakesSeveralModelsEachWithItsOwnPlacement) {
  testing::TempFolder folder;
  const std::string a = folder.file("a.stl"), b = folder.file("b.stl"), out = folder.file("out.gcode");
  write_stl(models::make_box(Vec3(10, 10, 2)), a, false);
  write_stl(models::make_box(Vec3(10, 10, 2)), b, false);
  const std::string common = " -o '" + out + "' -q --set nonplanar_layers=false --set skirts=0";
  // b goes to a given place; a alone is arranged (centred).
  const auto [code, output] = run_cli("'" + a + "' '" + b + "' --set center_on_bed=false --set translation_mm=[20,30,0]" + common);
  ASSERT_EQ(code, 0) << output;
  std::ifstream in(out);
  const ParsedGcode gcode = read_gcode(in, out);
  bool at_centre = false, at_given_place = false;
  for (const GcodeMove& m : gcode.moves) {
    if (!m.is_extrusion || m.layer < 0) continue;  // not the prime line of the start G-code
    at_centre |= std::abs(m.to.x() - 100) < 5.5 && std::abs(m.to.y() - 100) < 5.5;
    at_given_place |= std::abs(m.to.x() - 25) < 5.5 && std::abs(m.to.y() - 35) < 5.5;
    EXPECT_TRUE((m.to.x() > 94 && m.to.x() < 106) || (m.to.x() > 19 && m.to.x() < 31)) << m.to.transpose();
  }
  EXPECT_TRUE(at_centre);
  EXPECT_TRUE(at_given_place);
  // The same two on top of each other: refused with both names, no file left.
  std::filesystem::remove(out);
  const auto [bad_code, bad_output] =
      run_cli("'" + a + "' '" + b + "' --set center_on_bed=false --set translation_mm=[95,95,0]" + common);
  EXPECT_EQ(bad_code, 1) << bad_output;
  EXPECT_NE(bad_output.find("overlap"), std::string::npos) << bad_output;
  EXPECT_NE(bad_output.find(a), std::string::npos) << bad_output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace nps
