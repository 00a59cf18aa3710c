// Tests that PLY and OFF headers cannot make the reader allocate for elements the file lacks, nor hang it.
#include <gtest/gtest.h>

#include <string>

#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "support/input_error_expectation.hpp"
#include "support/temp_folder.hpp"

namespace nps {
namespace {

using testing::TempFolder;
using testing::throws_input_error;

std::string ply_tetrahedron(const std::string& vertex_count, const std::string& face_count) {
  return "ply\nformat ascii 1.0\nelement vertex " + vertex_count +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + face_count +
         "\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
}

std::string off_tetrahedron(const std::string& counts) {
  return "OFF\n# a comment\n" + counts + "\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
}

TEST(MeshHeaderCheck, WellFormedPlyAndOffStillLoadClosed) {
  TempFolder folder;
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"t.ply", ply_tetrahedron("4", "4")},
                                   {"t.off", off_tetrahedron("4 4 0")}}) {
    MeshReport report;
    const TriangleMesh mesh = load_mesh(folder.write(name, text), &report);
    EXPECT_EQ(mesh.facet_count(), 4u) << name;
    EXPECT_TRUE(report.watertight()) << name;
    EXPECT_NEAR(mesh.volume(), 1.0 / 6.0, 1e-9) << name;
  }
}

// Found by fuzz_mesh_file: assimp sized a 48 GB array from the header of a 300-byte PLY file and
// the process died of the allocation, before any limit of ours was asked.
TEST(MeshHeaderCheck, PlyCountBeyondTheFileSizeIsAnErrorNamingTheFile) {
  TempFolder folder;
  const std::string vertices = folder.write("vertices.ply", ply_tetrahedron("4000000000", "4"));
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(vertices); },
                                 {vertices, "4000000000 vertices", "bytes"}));
  const std::string faces = folder.write("faces.ply", ply_tetrahedron("4", "99999999999999999999999"));
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(faces); }, {faces, "element face 99999999999999999999999", "whole number"}));
}

// Found by fuzz_mesh_file as well: assimp's OFF reader allocates its face array by the count.
TEST(MeshHeaderCheck, OffCountBeyondTheFileSizeIsAnErrorNamingTheFile) {
  TempFolder folder;
  const std::string faces = folder.write("faces.off", off_tetrahedron("4 4000000000 0"));
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(faces); }, {faces, "OFF header declares 4000000000 faces"}));
  const std::string vertices = folder.write("vertices.off", off_tetrahedron("4000000000 4 0"));
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(vertices); }, {vertices, "4000000000 vertices"}));
}

// Found by fuzz_mesh_file in scripts/test_sanitizers: with a mangled element line in the header,
// assimp's PLY reader never returned (over a minute without the sanitizers, then killed).
TEST(MeshHeaderCheck, PlyHeaderLineOfNoKnownKindIsAnErrorNotAHang) {
  TempFolder folder;
  const std::string path = folder.write(
      "mangled.ply", "ply\nformat ascii 1.0\neleme.stlertex 4\nproperty floa\xd3 x\nproperty float y\n"
                     "property \x99loat z\n\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(path); }, {path, "no 'end_header'"}));
  const std::string endless = folder.write("endless.ply", "ply\nformat ascii 1.0\nelement vertex 0\n");
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(endless); }, {endless, "no 'end_header'"}));
}

}  // namespace
}  // namespace nps
