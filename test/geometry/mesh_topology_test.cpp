// Tests of build_mesh: vertex merging, degenerate and duplicate removal, normals, edges, orientation repair.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "support/input_error_expectation.hpp"
#include "support/mesh_models.hpp"

namespace nps {
namespace {

using testing::throws_input_error;

FacetSoup box_soup() { return models::to_facet_soup(models::make_box(Vec3(10, 20, 30))); }

void flip(std::array<Vec3f, 3>& facet) { std::swap(facet[1], facet[2]); }

TEST(BuildMesh, DuplicateCornersMergeIntoSharedVertices) {
  MeshReport report;
  const TriangleMesh box = build_mesh(box_soup(), &report);
  EXPECT_EQ(report.input_facets, 12u);
  EXPECT_EQ(box.vertices.size(), 8u) << "36 corners of a box are 8 vertices";
  EXPECT_EQ(report.vertices, 8u);
  EXPECT_TRUE(report.watertight());
}

TEST(BuildMesh, NegativeZeroMergesWithPositiveZero) {
  FacetSoup soup = box_soup();
  for (auto& facet : soup.facets)
    for (Vec3f& p : facet)
      if (p.x() == 0.0f) p.x() = -0.0f;
  soup.facets[0][0].x() = 0.0f;
  MeshReport report;
  EXPECT_EQ(build_mesh(soup, &report).vertices.size(), 8u);
  EXPECT_TRUE(report.watertight());
}

TEST(BuildMesh, OneFlippedFacetIsTurnedBackAndReported) {
  FacetSoup soup = box_soup();
  flip(soup.facets[5]);
  MeshReport report;
  const TriangleMesh box = build_mesh(soup, &report);
  EXPECT_EQ(report.flipped_facets, 1u);
  EXPECT_EQ(report.flipped_facets_repaired, 1u);
  EXPECT_TRUE(report.consistently_oriented());
  EXPECT_NEAR(box.volume(), 10.0 * 20.0 * 30.0, 1e-6);
  ASSERT_FALSE(report.repairs.empty());
  bool reported = false;
  for (const std::string& line : report.repairs) reported = reported || line.find("turned 1 facets") != std::string::npos;
  EXPECT_TRUE(reported) << "no repair line tells the user about the flipped facet";
}

TEST(BuildMesh, InsideOutClosedMeshIsTurnedOutward) {
  FacetSoup soup = box_soup();
  for (auto& facet : soup.facets) flip(facet);
  MeshReport report;
  const TriangleMesh box = build_mesh(soup, &report);
  EXPECT_GT(box.volume(), 0.0);
  EXPECT_EQ(report.flipped_facets, 0u) << "all facets agree with each other; only the whole part was inside out";
  for (std::size_t f = 0; f < box.facet_count(); ++f) {
    const Vec3 outward = box.corner(f, 0) - Vec3(5, 10, 15);
    EXPECT_GT(box.facet_normals[f].dot(outward), 0.0) << "facet " << f << " normal points inward";
  }
}

TEST(BuildMesh, OpenMeshReportsItsOpenEdges) {
  FacetSoup soup = box_soup();
  soup.facets.erase(soup.facets.begin());  // half of one side gone: a triangular hole
  soup.normals.erase(soup.normals.begin());
  MeshReport report;
  const TriangleMesh box = build_mesh(soup, &report);
  EXPECT_EQ(report.open_edges, 3u);
  EXPECT_FALSE(report.watertight());
  int open_sides = 0;
  for (const auto& n : box.neighbours)
    for (int g : n) open_sides += g < 0 ? 1 : 0;
  EXPECT_EQ(open_sides, 3);
}

TEST(BuildMesh, NeighboursAreMutualAcrossTheSharedEdge) {
  const TriangleMesh sphere = models::make_quarter_sphere(10.0, 500);
  for (std::size_t f = 0; f < sphere.facet_count(); ++f)
    for (int e = 0; e < 3; ++e) {
      const int g = sphere.neighbours[f][static_cast<std::size_t>(e)];
      ASSERT_GE(g, 0);
      const auto& other = sphere.neighbours[static_cast<std::size_t>(g)];
      EXPECT_TRUE(other[0] == static_cast<int>(f) || other[1] == static_cast<int>(f) || other[2] == static_cast<int>(f));
    }
}

TEST(BuildMesh, ThirdFacetOnAnEdgeMakesItNonManifold) {
  FacetSoup soup = box_soup();
  // A fin standing on the bottom edge from (0,0,0) to (10,0,0).
  soup.facets.push_back({Vec3f(0, 0, 0), Vec3f(10, 0, 0), Vec3f(5, -5, 0)});
  soup.normals.push_back(Vec3f::Zero());
  MeshReport report;
  build_mesh(soup, &report);
  EXPECT_EQ(report.non_manifold_edges, 1u);
  EXPECT_FALSE(report.watertight());
}

TEST(BuildMesh, DuplicateFacetsAreRemoved) {
  FacetSoup soup = box_soup();
  soup.facets.push_back({soup.facets[3][1], soup.facets[3][2], soup.facets[3][0]});
  soup.normals.push_back(soup.normals[3]);
  MeshReport report;
  const TriangleMesh box = build_mesh(soup, &report);
  EXPECT_EQ(box.facet_count(), 12u);
  EXPECT_TRUE(report.watertight());
}

TEST(BuildMesh, ZeroAndWrongNormalsAreRecomputedFromTheWinding) {
  FacetSoup soup = box_soup();
  soup.normals[0] = Vec3f::Zero();
  soup.normals[1] = -soup.normals[1];
  MeshReport report;
  const TriangleMesh box = build_mesh(soup, &report);
  EXPECT_EQ(report.normals_recomputed, 2u);
  for (std::size_t f = 0; f < box.facet_count(); ++f) EXPECT_NEAR(box.facet_normals[f].norm(), 1.0, 1e-12);
}

TEST(BuildMesh, DegenerateFacetsAreDroppedAndCounted) {
  FacetSoup soup = box_soup();
  soup.facets.push_back({Vec3f(1, 1, 1), Vec3f(1, 1, 1), Vec3f(2, 2, 2)});  // repeated corner
  soup.facets.push_back({Vec3f(0, 0, 0), Vec3f(1, 1, 1), Vec3f(2, 2, 2)});  // collinear
  soup.normals.resize(soup.facets.size(), Vec3f::Zero());
  MeshReport report;
  const TriangleMesh box = build_mesh(soup, &report);
  EXPECT_EQ(report.degenerate_facets_removed, 2u);
  EXPECT_EQ(box.facet_count(), 12u);
  EXPECT_TRUE(report.watertight());
}

TEST(BuildMesh, NanCoordinateIsRejectedNamingTheFacet) {
  FacetSoup soup = box_soup();
  soup.facets[4][2].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(throws_input_error([&] { build_mesh(soup, nullptr); }, {"facet #5", "NaN or infinite"}));
}

TEST(BuildMesh, SoupWithoutUsableFacetIsRejected) {
  EXPECT_TRUE(throws_input_error([] { build_mesh(FacetSoup{}, nullptr); }, {"no facets"}));
  FacetSoup flat;
  flat.facets.push_back({Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(2, 0, 0)});
  EXPECT_TRUE(throws_input_error([&] { build_mesh(flat, nullptr); }, {"no usable facet"}));
}

TEST(BuildMesh, BoundsAndVolumeOfABox) {
  const TriangleMesh box = build_mesh(box_soup(), nullptr);
  EXPECT_EQ(box.bounds().min, Vec3(0, 0, 0));
  EXPECT_EQ(box.bounds().max, Vec3(10, 20, 30));
  EXPECT_NEAR(box.volume(), 6000.0, 1e-9);
}

}  // namespace
}  // namespace nps
