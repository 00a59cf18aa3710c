// The indexed triangle mesh every stage works on, with its edge and neighbour topology.
#pragma once

// Geometry gives cross(); without it a cross() call compiles but fails to link.
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "nonplanar_slicer/geometry/point.hpp"

namespace nps {

// Facets as they come out of a file: three corners each, in file order, plus the file's normal
// (zero when the file gave none or a zero one).
struct FacetSoup {
  std::vector<std::array<Vec3f, 3>> facets;
  std::vector<Vec3f> normals;  // one per facet, may be zero
};

// What building the mesh found and what it repaired; the CLI prints it, tests check it.
struct MeshReport {
  std::size_t input_facets = 0;
  std::size_t vertices = 0;                   // after merging
  std::size_t degenerate_facets_removed = 0;  // zero-area or repeated corners
  std::size_t normals_recomputed = 0;         // file normal zero or disagreeing with the winding
  std::size_t open_edges = 0;                 // edges used by one facet only
  std::size_t non_manifold_edges = 0;         // edges used by more than two facets
  std::size_t flipped_facets = 0;             // facets whose winding disagreed with a neighbour
  std::size_t flipped_facets_repaired = 0;    // of those, turned around unambiguously
  bool watertight() const { return open_edges == 0 && non_manifold_edges == 0; }
  bool consistently_oriented() const { return flipped_facets == flipped_facets_repaired; }
  // One line per repair done, for the user ("merged 3 duplicate facets", ...).
  std::vector<std::string> repairs;
};

// Counter-clockwise facets (seen from outside) over shared, merged vertices, in millimetres.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> facets;
  std::vector<Vec3> facet_normals;  // unit length, pointing out
  // neighbours[f][e]: the facet across edge e (corner e to corner e+1) of facet f; -1 if the
  // edge is open or shared by more than two facets.
  std::vector<std::array<int, 3>> neighbours;

  std::size_t facet_count() const { return facets.size(); }
  Vec3 corner(std::size_t facet, int corner_index) const {
    return vertices[static_cast<std::size_t>(facets[facet][static_cast<std::size_t>(corner_index)])];
  }
  BoundingBox3 bounds() const;
  // Signed volume in mm^3 (positive for an outward-oriented closed mesh).
  double volume() const;
};

// Merges vertices, drops degenerate facets, recomputes zero or wrong normals, builds the
// neighbour topology and repairs facet orientation where that is unambiguous. Throws
// InputError when 'soup' holds NaN or infinite coordinates or no usable facet.
TriangleMesh build_mesh(const FacetSoup& soup, MeshReport* report);

// Fills 'mesh.facet_normals' with the unit normals of the facets' windings.
void compute_facet_normals(TriangleMesh& mesh);

// Rebuilds 'mesh.neighbours' from the facets; counts open and non-manifold edges in 'report'
// (when given).
void build_neighbours(TriangleMesh& mesh, MeshReport* report);

// Turns facets that disagree with the majority of their edge-connected component, then turns
// closed components of negative volume outward; needs 'mesh.neighbours'. Counts in 'report'.
void repair_orientation(TriangleMesh& mesh, MeshReport* report);

// Placement of the part on the bed: scale, then rotate (about the part's centre, X then Y then
// Z), then either centre on the bed (x, y) or translate; in all cases the part is set down on
// z = 0.
struct Placement {
  double scale = 1.0;
  Vec3 rotation_deg = Vec3::Zero();
  Vec3 translation_mm = Vec3::Zero();
  bool center_on_bed = true;
};

// Applies 'placement' to 'mesh' in place for a bed of 'bed_size_mm' (x, y).
void place_mesh(TriangleMesh& mesh, const Placement& placement, const Vec2& bed_size_mm);

}  // namespace nps
