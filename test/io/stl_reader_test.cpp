// Tests of the STL reader and writer: exact round trips, format detection, every bad input rejected clearly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>

#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "support/input_error_expectation.hpp"
#include "support/mesh_models.hpp"
#include "support/temp_folder.hpp"

namespace nps {
namespace {

using testing::TempFolder;
using testing::throws_input_error;

// A binary STL whose header announces 'announced' facets and which holds the given records
// (12 floats each: normal, three corners).
std::string binary_stl(std::uint32_t announced, const std::vector<std::array<float, 12>>& records,
                       const std::string& header_text = "test") {
  std::string data(84, '\0');
  std::memcpy(&data[0], header_text.data(), std::min<std::size_t>(header_text.size(), 80));
  std::memcpy(&data[80], &announced, 4);
  for (const auto& record : records) {
    char bytes[50] = {};
    std::memcpy(bytes, record.data(), 48);
    data.append(bytes, 50);
  }
  return data;
}

std::array<float, 12> triangle_record(float offset = 0.0f) {
  return {0, 0, 1, offset, 0, 0, offset + 1, 0, 0, offset, 1, 0};
}

void expect_same_geometry(const TriangleMesh& expected, const TriangleMesh& actual) {
  ASSERT_EQ(expected.facet_count(), actual.facet_count());
  ASSERT_EQ(expected.vertices.size(), actual.vertices.size());
  for (std::size_t f = 0; f < expected.facet_count(); ++f)
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(expected.corner(f, c).cast<float>(), actual.corner(f, c).cast<float>())
          << "facet " << f << " corner " << c << " changed in the round trip";
}

TEST(StlReader, BinaryRoundTripKeepsEveryCoordinate) {
  TempFolder folder;
  const TriangleMesh sphere = models::make_quarter_sphere(40.0, 3800);
  write_stl(sphere, folder.file("sphere.stl"));
  MeshReport report;
  const TriangleMesh back = load_mesh(folder.file("sphere.stl"), &report);
  expect_same_geometry(sphere, back);
  EXPECT_TRUE(report.watertight());
  EXPECT_EQ(report.normals_recomputed, 0u) << "the written normals agree with the winding";
}

TEST(StlReader, AsciiRoundTripKeepsEveryCoordinate) {
  TempFolder folder;
  const TriangleMesh waves = models::make_sincos_waves(40.0, 4.0, 10.0, 40.0, 20);
  write_stl(waves, folder.file("waves.stl"), /*ascii=*/true);
  MeshReport report;
  const TriangleMesh back = load_mesh(folder.file("waves.stl"), &report);
  expect_same_geometry(waves, back);
  EXPECT_TRUE(report.watertight());
}

TEST(StlReader, BinaryFileWhoseHeaderStartsWithSolidIsReadAsBinary) {
  const std::string data = binary_stl(2, {triangle_record(0), triangle_record(5)}, "solid but binary");
  const FacetSoup soup = read_stl(data, "header.stl");
  ASSERT_EQ(soup.facets.size(), 2u);
  EXPECT_EQ(soup.facets[1][1], Vec3f(6, 0, 0));
}

TEST(StlReader, AsciiWithSeveralSolidsAndSignedNumbersIsRead) {
  const std::string data =
      "solid a\nfacet normal 0 0 +1\nouter loop\nvertex 0 0 0\nvertex 1e0 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "endsolid a\nsolid b\n  facet normal 0 0 0 outer loop vertex 0 0 -1.5 vertex 1 0 -1.5 vertex 0 1 -1.5\n"
      "  endloop endfacet\nendsolid\n";
  const FacetSoup soup = read_stl(data, "two_solids.stl");
  ASSERT_EQ(soup.facets.size(), 2u);
  EXPECT_FLOAT_EQ(soup.facets[1][2].z(), -1.5f);
}

TEST(StlReader, MissingFileIsRejectedWithItsPath) {
  EXPECT_TRUE(throws_input_error([] { read_mesh_file("/nonexistent/folder/part.stl"); },
                                 {"/nonexistent/folder/part.stl", "does not exist"}));
}

TEST(StlReader, EmptyFileIsRejected) {
  TempFolder folder;
  const std::string path = folder.write("empty.stl", "");
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(path); }, {path, "empty"}));
}

TEST(StlReader, TruncatedBinaryIsRejected) {
  TempFolder folder;
  const std::string path = folder.write("truncated.stl", binary_stl(12, {triangle_record(), triangle_record(2)}));
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(path); }, {path, "truncated", "12 facets"}));
  const std::string short_header = folder.write("short.stl", std::string(40, 'x'));
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(short_header); }, {short_header, "84-byte header"}));
}

TEST(StlReader, FacetCountDisagreeingWithFileSizeIsRejected) {
  TempFolder folder;
  std::string data = binary_stl(1, {triangle_record(), triangle_record(2)});
  const std::string path = folder.write("too_long.stl", data);
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(path); }, {path, "disagrees with the file size", "134 bytes"}));
}

TEST(StlReader, FacetCountOverTheLimitIsRejectedBeforeAllocating) {
  TempFolder folder;
  // Four billion facets announced in a 134-byte file: the count is checked against the file's
  // size before anything is allocated, and the message says both.
  const std::string path = folder.write("huge_count.stl", binary_stl(0xFFFFFFFFu, {triangle_record()}));
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(path); }, {path, "4294967295 facets", "134 bytes"}));
  MeshLimits small;
  small.max_facets = 1;
  const std::string two = folder.write("two.stl", binary_stl(2, {triangle_record(), triangle_record(2)}));
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(two, small); }, {two, "over the limit max_facets = 1"}));
  const std::string ascii = folder.write("two_ascii.stl", "solid x\n" + std::string(
      "facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 vertex 0 1 0 endloop endfacet\n") +
      "facet normal 0 0 1 outer loop vertex 0 0 1 vertex 1 0 1 vertex 0 1 1 endloop endfacet\nendsolid x\n");
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(ascii, small); }, {ascii, "over the limit"}));
}

TEST(StlReader, FileOverTheSizeLimitIsRejected) {
  TempFolder folder;
  const std::string path = folder.write("big.stl", binary_stl(1, {triangle_record()}));
  MeshLimits limits;
  limits.max_file_size_mb = 0;
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(path, limits); }, {path, "max_file_size_mb"}));
}

TEST(StlReader, NanOrInfiniteCoordinateIsRejectedNamingTheFacet) {
  TempFolder folder;
  std::array<float, 12> bad = triangle_record();
  bad[7] = std::numeric_limits<float>::quiet_NaN();
  const std::string path = folder.write("nan.stl", binary_stl(3, {triangle_record(), bad, triangle_record(3)}));
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(path); }, {path, "facet #2", "NaN or infinite"}));
  const std::string ascii = folder.write("inf.stl",
      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex inf 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n");
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(ascii); }, {ascii, "facet #1", "NaN or infinite"}));
}

TEST(StlReader, FileWithZeroFacetsIsRejected) {
  TempFolder folder;
  const std::string binary = folder.write("zero.stl", binary_stl(0, {}));
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(binary); }, {binary, "no facets"}));
  const std::string ascii = folder.write("zero_ascii.stl", "solid nothing\nendsolid nothing\n");
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(ascii); }, {ascii, "no facets"}));
}

TEST(StlReader, AsciiSyntaxErrorNamesTheLine) {
  TempFolder folder;
  const std::string path = folder.write("syntax.stl",
      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 zero 0\nvertex 0 1 0\nendloop\nendfacet\n");
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(path); }, {path, "line 5", "expected a number", "'zero'"}));
  const std::string cut = folder.write("cut.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n");
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(cut); }, {cut, "expected 'vertex'", "end of the file"}));
}

TEST(StlReader, DegenerateOnlyFileIsRejectedByLoadMesh) {
  TempFolder folder;
  const std::array<float, 12> point_like = {0, 0, 1, 1, 1, 1, 1, 1, 1, 2, 2, 2};
  const std::string path = folder.write("degenerate.stl", binary_stl(1, {point_like}));
  MeshReport report;
  EXPECT_TRUE(throws_input_error([&] { load_mesh(path, &report); }, {path, "no usable facet"}));
}

TEST(StlReader, UnknownExtensionListsTheSupportedFormats) {
  TempFolder folder;
  const std::string path = folder.write("part.xyz", "1 2 3\n");
  EXPECT_TRUE(throws_input_error([&] { read_mesh_file(path); }, {path, "'.xyz'", ".stl", ".obj", ".3mf"}));
}

TEST(StlWriter, UnwritableTargetIsRejectedAndLeavesNoFile) {
  TempFolder folder;
  const std::string path = folder.file("missing_folder/part.stl");
  EXPECT_TRUE(throws_input_error([&] { write_stl(models::make_box(Vec3(1, 1, 1)), path); }, {path}));
  EXPECT_TRUE(std::filesystem::is_empty(folder.path())) << "a partial file was left behind";
}

TEST(StlWriter, RewritingReplacesTheFileAndLeavesNoTemporary) {
  TempFolder folder;
  write_stl(models::make_box(Vec3(1, 1, 1)), folder.file("box.stl"));
  write_stl(models::make_box(Vec3(2, 2, 2)), folder.file("box.stl"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path()), std::filesystem::directory_iterator()), 1);
  EXPECT_EQ(std::filesystem::file_size(folder.file("box.stl")), 84u + 50u * 12u);
}

}  // namespace
}  // namespace nps
