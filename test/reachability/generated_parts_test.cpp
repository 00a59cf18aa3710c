// Tests of the generated parts the property tests stand on: closed, on the bed, deterministic, and varied.
#include "support/generated_parts.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace nps::models {
namespace {

TEST(GeneratedParts, FiftyPartsAreClosedSolidsThatFitA200MmBed) {
  int with_posts = 0, with_walls = 0, with_valleys = 0, with_saddles = 0, with_ramps = 0;
  for (const GeneratedPart& p : make_generated_parts(50)) {
    SCOPED_TRACE(p.name + ": " + p.description);
    const BoundingBox3 b = p.mesh.bounds();
    EXPECT_GE(b.min.z(), 0.0);
    EXPECT_LE(b.max.x() - b.min.x(), 200.0);
    EXPECT_LE(b.max.y() - b.min.y(), 200.0);
    EXPECT_GT(p.mesh.volume(), 1000.0) << "a solid of some size, outward";
    with_posts += p.description.find("post") != std::string::npos;
    with_walls += p.description.find("wall") != std::string::npos;
    with_valleys += p.description.find("valley") != std::string::npos;
    with_saddles += p.description.find("saddle") != std::string::npos;
    with_ramps += p.description.find("ramp") != std::string::npos;
  }
  // Every feature appears on a good share of the parts, so the property tests see all of them.
  EXPECT_GE(with_posts, 15);
  EXPECT_GE(with_walls, 10);
  EXPECT_GE(with_valleys, 15);
  EXPECT_GE(with_saddles, 10);
  EXPECT_GE(with_ramps, 15);
}

TEST(GeneratedParts, TheSameSeedGivesTheSameMeshAndOtherSeedsOtherMeshes) {
  const GeneratedPart a = make_generated_part(7), b = make_generated_part(7), c = make_generated_part(8);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i)
    ASSERT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]) << "vertex " << i;
  EXPECT_EQ(a.description, b.description);
  EXPECT_NE(a.description, c.description);
}

TEST(GeneratedParts, HandMadeCasesAreClosedSolids) {
  for (const GeneratedPart& p : make_hand_made_cases()) {
    SCOPED_TRACE(p.name);
    EXPECT_GT(p.mesh.volume(), 1000.0);
    EXPECT_GE(p.mesh.bounds().min.z(), 0.0);
  }
}

// The steepest facet slope (degrees) among the facets whose centroid satisfies 'where'.
template <typename Where>
double steepest_deg(const TriangleMesh& mesh, Where where) {
  double steepest = 0.0;
  for (std::size_t f = 0; f < mesh.facet_count(); ++f) {
    const Vec3 centroid = (mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3.0;
    if (mesh.facet_normals[f].z() <= 0.0 || centroid.z() < 0.5 || !where(centroid)) continue;
    steepest = std::max(steepest, std::acos(mesh.facet_normals[f].z()) * 180.0 / M_PI);
  }
  return steepest;
}

TEST(GeneratedParts, OverlappingDomesAreAtMost18DegreeDomeBesideA26DegreeValleyFlank) {
  const TriangleMesh domes = make_overlapping_domes();
  // The lower dome: centre (22, 22), footprint radius 15; the higher one centre (46, 22).
  const auto on_lower = [](const Vec3& c) { return std::hypot(c.x() - 22.0, c.y() - 22.0) < 15.0 && c.x() < 31.0; };
  const auto valley_flank = [](const Vec3& c) { return c.x() > 29.0 && c.x() < 34.0 && std::abs(c.y() - 22.0) < 3.0; };
  EXPECT_LE(steepest_deg(domes, on_lower), 18.5);
  EXPECT_GE(steepest_deg(domes, valley_flank), 24.0);
  EXPECT_LE(steepest_deg(domes, valley_flank), 28.0);
}

TEST(GeneratedParts, RampsRiseAtTheirStatedAngles) {
  const auto everywhere = [](const Vec3&) { return true; };
  EXPECT_NEAR(steepest_deg(make_ramp_with_post(), everywhere), 6.0, 0.01);
  EXPECT_NEAR(steepest_deg(make_ramp_beside_wall(false), everywhere), 5.0, 0.01);
  EXPECT_NEAR(steepest_deg(make_ramp_beside_wall(true), everywhere), 5.0, 0.01);
}

}  // namespace
}  // namespace nps::models
