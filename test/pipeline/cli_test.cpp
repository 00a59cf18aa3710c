// Tests of the nps_slice command line: success, and bad input answered with a clear error, a
// non-zero exit and no output file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "reachability/sliced_part.hpp"
#include "support/mesh_models.hpp"
#include "support/temp_folder.hpp"

namespace nps {
namespace {

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CliRun run_cli(const std::string& arguments) {
  CliRun run;
  const std::string command = std::string(NPS_CLI) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) run.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (run.exit_code == 0) check::expect_cli_print_order(arguments);
  return run;
}

std::string binary_stl_header(std::uint32_t count) {
  std::string bytes(80, ' ');
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  return bytes;
}

std::string facet_bytes(const std::array<float, 12>& values) {
  std::string bytes(reinterpret_cast<const char*>(values.data()), 48);
  bytes.append(2, '\0');
  return bytes;
}

class Cli : public ::testing::Test {
 protected:
  testing::TempFolder folder;
  std::string out() const { return folder.file("out.gcode"); }
  // Runs the CLI on 'model' and checks the refusal: exit code, words in the message, no file.
  void expect_refused(const std::string& model, const std::vector<std::string>& words, const std::string& extra = "") {
    const CliRun run = run_cli("'" + model + "' -o '" + out() + "' -q " + extra);
    EXPECT_NE(run.exit_code, 0) << run.output;
    for (const std::string& word : words) EXPECT_NE(run.output.find(word), std::string::npos) << "missing '" << word << "' in: " << run.output;
    EXPECT_FALSE(std::filesystem::exists(out())) << "a refused job must leave no output file";
    EXPECT_FALSE(std::filesystem::exists(out() + ".part"));
  }
};

TEST_F(Cli, SlicesAModelAndPrintsTheSummary) {
  const std::string model = folder.file("cube.stl");
  write_stl(models::make_box(Vec3(20, 20, 10)), model);
  const CliRun run = run_cli(model + " -o " + out() + " --set layer_height_mm=0.25 --set first_layer_height_mm=0.3");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // 0.3 + 38 x 0.25 = 9.8, then a thin 0.2 mm layer up to 10.
  EXPECT_NE(run.output.find("layers:         40"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("estimated time"), std::string::npos);
  EXPECT_NE(run.output.find("filament"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(out()));
}

TEST_F(Cli, ShippedProfilesWorkByName) {
  const std::string model = folder.file("cube.stl");
  write_stl(models::make_box(Vec3(10, 10, 5)), model);
  for (const char* profile : {"ultimaker2", "generic_marlin"}) {
    const CliRun run = run_cli(model + " -o " + out() + " -q --profile " + profile);
    EXPECT_EQ(run.exit_code, 0) << profile << ": " << run.output;
  }
}

TEST_F(Cli, EmptyFileIsRefused) { expect_refused(folder.write("empty.stl", ""), {"empty.stl"}); }

TEST_F(Cli, TruncatedBinaryStlIsRefused) {
  std::string bytes = binary_stl_header(2) + facet_bytes({0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0});
  expect_refused(folder.write("truncated.stl", bytes), {"truncated.stl"});
}

TEST_F(Cli, FacetCountThatDisagreesWithTheFileSizeIsRefused) {
  std::string bytes = binary_stl_header(4000000000u) + facet_bytes({0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0});
  expect_refused(folder.write("count.stl", bytes), {"count.stl"});
}

TEST_F(Cli, NanCoordinatesAreRefused) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::string bytes = binary_stl_header(1) + facet_bytes({0, 0, 1, 0, 0, 0, nan, 0, 0, 0, 1, 0});
  expect_refused(folder.write("nan.stl", bytes), {"nan.stl"});
}

TEST_F(Cli, ZeroFacetsAreRefused) { expect_refused(folder.write("zero.stl", binary_stl_header(0)), {"zero.stl"}); }

TEST_F(Cli, MissingFileIsRefused) { expect_refused(folder.file("nowhere.stl"), {"nowhere.stl"}); }

TEST_F(Cli, PartLargerThanTheBedIsRefused) {
  const std::string model = folder.file("big.stl");
  write_stl(models::make_box(Vec3(300, 20, 10)), model);
  expect_refused(model, {"bed"});
}

TEST_F(Cli, ImpossibleOptionsAreRefusedNamingTheKey) {
  const std::string model = folder.file("cube.stl");
  write_stl(models::make_box(Vec3(10, 10, 5)), model);
  expect_refused(model, {"layer_height_mm"}, "--set layer_height_mm=-0.2");
  expect_refused(model, {"layer_height_mm"}, "--set layer_height_mm=0.5");  // above 0.8 x nozzle
  expect_refused(model, {"layer_heigth_mm", "layer_height_mm"}, "--set layer_heigth_mm=0.2");
  expect_refused(model, {"perimeters"}, "--set perimeters=0 --set infill_density_percent=0 "
                                        "--set top_solid_layers=0 --set bottom_solid_layers=0");
  expect_refused(model, {"nowhere_profile"}, "--profile nowhere_profile");
}

TEST_F(Cli, MeshWithAFlippedFacetIsRepairedAndTheRepairReported) {
  FacetSoup soup = models::to_facet_soup(models::make_box(Vec3(20, 20, 10)));
  std::swap(soup.facets[3][1], soup.facets[3][2]);
  soup.normals[3] = Vec3f::Zero();
  // Written as raw facets: write_stl takes a mesh, and building one would repair the damage.
  std::string bytes = binary_stl_header(static_cast<std::uint32_t>(soup.facets.size()));
  for (const auto& f : soup.facets) {
    bytes += facet_bytes({0, 0, 0, f[0].x(), f[0].y(), f[0].z(), f[1].x(), f[1].y(), f[1].z(), f[2].x(), f[2].y(), f[2].z()});
  }
  const CliRun run = run_cli(folder.write("flipped.stl", bytes) + " -o " + out());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("note:           mesh:"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("consistently oriented"), std::string::npos) << run.output;
}

TEST_F(Cli, MeshWithAHoleSlicesAndSaysItIsNotWatertight) {
  FacetSoup soup = models::to_facet_soup(models::make_cylinder(10.0, 0.0, 10.0, 360));
  std::string bytes = binary_stl_header(static_cast<std::uint32_t>(soup.facets.size() - 1));
  for (std::size_t i = 0; i < soup.facets.size(); ++i) {
    if (i == soup.facets.size() / 2) continue;  // a wall facet missing
    const auto& f = soup.facets[i];
    bytes += facet_bytes({0, 0, 0, f[0].x(), f[0].y(), f[0].z(), f[1].x(), f[1].y(), f[1].z(), f[2].x(), f[2].y(), f[2].z()});
  }
  const CliRun run = run_cli(folder.write("holed.stl", bytes) + " -o " + out());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("NOT watertight"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("open edges"), std::string::npos) << run.output;
}

TEST_F(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run_cli("").exit_code, 2);
  EXPECT_EQ(run_cli("model.stl").exit_code, 2) << "no -o";
  EXPECT_EQ(run_cli("--bogus").exit_code, 2);
}

}  // namespace
}  // namespace nps
