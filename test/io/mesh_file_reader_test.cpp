// Tests of mesh file loading beyond STL: assimp formats, the bundled example, a million-facet file.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "support/input_error_expectation.hpp"
#include "support/mesh_models.hpp"
#include "support/temp_folder.hpp"

namespace nps {
namespace {

using testing::TempFolder;
using testing::throws_input_error;

// A unit cube as OBJ with quad faces, counter-clockwise from outside; assimp triangulates it.
const char* const kCubeObj =
    "# unit cube\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

TEST(MeshFileReader, ObjIsReadThroughAssimpAsAClosedMesh) {
  TempFolder folder;
  const std::string path = folder.write("cube.obj", kCubeObj);
  MeshReport report;
  const TriangleMesh cube = load_mesh(path, &report);
  EXPECT_EQ(cube.facet_count(), 12u);
  EXPECT_EQ(cube.vertices.size(), 8u);
  EXPECT_TRUE(report.watertight());
  EXPECT_EQ(report.flipped_facets, 0u);
  EXPECT_NEAR(cube.volume(), 1.0, 1e-9);
}

TEST(MeshFileReader, UppercaseExtensionIsAccepted) {
  TempFolder folder;
  const std::string path = folder.write("CUBE.OBJ", kCubeObj);
  EXPECT_EQ(read_mesh_file(path).facets.size(), 12u);
}

TEST(MeshFileReader, BrokenObjIsRejectedWithThePath) {
  TempFolder folder;
  const std::string path = folder.write("broken.obj", "v 0 0 0\nf 1 2 3\n");
  EXPECT_TRUE(throws_input_error([&] { load_mesh(path, nullptr); }, {path}));
}

TEST(MeshFileReader, BundledQuarterSphereIsTheThesisModel) {
  MeshReport report;
  const TriangleMesh sphere = load_mesh(std::string(NPS_SOURCE_DIR) + "/models/quarter_sphere.stl", &report);
  EXPECT_TRUE(report.watertight());
  EXPECT_EQ(report.flipped_facets, 0u);
  EXPECT_NEAR(sphere.volume(), M_PI * 40.0 * 40.0 * 40.0 / 3.0, 0.01 * M_PI * 40.0 * 40.0 * 40.0 / 3.0);
  EXPECT_NEAR(sphere.bounds().max.z(), 40.0, 1e-4);
}

// Logs (does not assert) the read and build time of the big thesis model; speed is judged in
// bench/, not by a timed test.
TEST(MeshFileReader, MillionFacetQuarterSphereLoadsWatertight) {
  TempFolder folder;
  const std::string path = folder.file("quarter_sphere_1m.stl");
  write_stl(models::make_quarter_sphere(40.0, 1000000), path);
  const auto start = std::chrono::steady_clock::now();
  const FacetSoup soup = read_mesh_file(path);
  const auto read_done = std::chrono::steady_clock::now();
  MeshReport report;
  const TriangleMesh mesh = build_mesh(soup, &report);
  const auto built = std::chrono::steady_clock::now();
  using ms = std::chrono::duration<double, std::milli>;
  std::cout << "[ timing ] read " << soup.facets.size() << " facets: " << ms(read_done - start).count()
            << " ms, build_mesh: " << ms(built - read_done).count() << " ms\n";
  EXPECT_GT(mesh.facet_count(), 900000u);
  EXPECT_TRUE(report.watertight());
  EXPECT_EQ(report.flipped_facets, 0u);
}

}  // namespace
}  // namespace nps
