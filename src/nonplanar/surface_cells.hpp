// A nonplanar surface on the reachability walk's grid: its cells, its height there and what the
// walk decided (private to nonplanar/).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "nonplanar_slicer/nonplanar/cell_grid.hpp"
#include "nonplanar_slicer/nonplanar/nonplanar_surface.hpp"
#include "nonplanar_slicer/slicing/layers.hpp"

namespace nps {

// One surface on the grid: its cells, its height there, and what the walk decided.
struct SurfaceCells {
  NonplanarSurface* surface = nullptr;
  // Grid cells whose centre lies in the found projection, or just beside it: the planar slices
  // and the projection are different cuts of one mesh, and a sliver of slice left outside the
  // projection is the surface's own border, not material standing beside it.
  std::vector<int> cells;
  std::vector<char> tested;    // the centre lies in the projection: the head stands there
  std::vector<float> height;   // the surface's z at each cell centre
  std::vector<char> kept;      // the top shell (and so the stack) prints nonplanar there
  std::vector<std::vector<char>> lower_blocked;  // per shell >= 1: that shell cannot print there
  float tip_allowance = 0.0f;  // the surface may fall this much within a cell from its centre
  int home = 0;
  std::map<std::string, double> cut_by_part;  // mm2 cut (with the neighbours), by the part of the head that hit
  int first_cut_layer = -1;
  double uncovered_bound_mm2 = 0.0;    // at most this much of the projection lies in no cell
  bool given_up = false;               // cut below the minimum area: prints planar
  std::vector<char> kept_when_given_up;  // what was left of it then
};

// The surface 's' on 'grid' for a stack of 'shells' shells, all of it kept so far.
SurfaceCells surface_cells(const TriangleMesh& mesh, const CellGrid& grid, NonplanarSurface& s,
                           const std::vector<Layer>& layers, int shells);

// Writes what the walk decided into the surface: the kept projection, the verdict and why.
void record_verdict(const CellGrid& grid, SurfaceCells& sc, double min_area_mm2);

}  // namespace nps
