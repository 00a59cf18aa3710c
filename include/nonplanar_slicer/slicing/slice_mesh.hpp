// Cuts a triangle mesh with horizontal planes into ExPolygons (contours with holes).
#pragma once

#include <cstddef>
#include <vector>

#include "nonplanar_slicer/common/progress.hpp"
#include "nonplanar_slicer/geometry/polygon.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps {

// What slicing had to mend: chains left open by holes in the mesh.
struct SliceReport {
  std::size_t open_chains_closed = 0;   // joined to a nearby chain or closed on themselves
  std::size_t open_chains_dropped = 0;  // too far from anything to close
};

// Cuts 'mesh' at each height of 'slice_z_mm'. A vertex on a plane counts as below it, so a
// plane through a vertex or an edge gives the same loops as a plane just above it. Loops are
// chained over the mesh's edges (exact, no coordinate matching); holes are clockwise.
std::vector<ExPolygons> slice_mesh(const TriangleMesh& mesh, const std::vector<double>& slice_z_mm,
                                   SliceReport* report = nullptr,
                                   const ProgressCallback& progress = {});

}  // namespace nps
