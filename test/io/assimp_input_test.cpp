// Tests that broken files in assimp's formats end in an InputError naming the file, never in an abort inside assimp.
#include <gtest/gtest.h>

#include <string>

#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "support/input_error_expectation.hpp"
#include "support/temp_folder.hpp"

namespace nps {
namespace {

using testing::TempFolder;
using testing::throws_input_error;

// Found by fuzz_mesh_file: the NUL bytes leave the second face without indices, and assimp's
// triangulation, run on it unchecked, stopped the whole process in an assert.
TEST(AssimpInput, OffFaceCutByNulBytesIsAnErrorNotAnAbort) {
  TempFolder folder;
  static const char kText[] = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 \0\0\0\0" "3\n3 0 3 2\n3 1 2 3\n";
  const std::string text(kText, sizeof kText - 1);
  const std::string path = folder.write("nul.off", text);
  EXPECT_TRUE(throws_input_error([&] { load_mesh(path, nullptr); }, {path, "cannot be read"}));
}

// Found by fuzz_mesh_file: a face line cut short ("3oat x") gives a face of no corners, which
// passed assimp's validation and made its triangulation abort the process.
TEST(AssimpInput, PlyFaceWithoutCornersIsAnErrorNotAnAbort) {
  TempFolder folder;
  const std::string path = folder.write(
      "cut.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "3 0 2 1\n3 0 1 3\n3oat x\nproperty float y\n 0 3 2\n3 1 2 3\n");
  EXPECT_TRUE(throws_input_error([&] { load_mesh(path, nullptr); }, {path, "has no corners"}));
}

TEST(AssimpInput, ObjFaceIndexPastTheVerticesIsAnError) {
  TempFolder folder;
  const std::string path = folder.write("far.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 99\n");
  EXPECT_TRUE(throws_input_error([&] { load_mesh(path, nullptr); }, {path}));
}

TEST(AssimpInput, MixedPolygonsPointsAndLinesKeepOnlyTheSurface) {
  TempFolder folder;
  // A quad, a line and a point: only the quad's two triangles are surface.
  const std::string path =
      folder.write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nl 1 3\np 2\n");
  const FacetSoup soup = read_mesh_file(path);
  EXPECT_EQ(soup.facets.size(), 2u);
}

}  // namespace
}  // namespace nps
