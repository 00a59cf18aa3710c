// Where the vertical line through each cell centre crosses a mesh: the model's top (a ray cast from above) and its inside.
#pragma once

#include <cstddef>
#include <vector>

#include "checker/check_options.hpp"
#include "checker/height_field.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps::check {

class MeshColumns {
 public:
  // Rasterises every non-vertical facet of 'mesh' onto the cell centres of 'frame'.
  MeshColumns(const TriangleMesh& mesh, const GridFrame& frame);

  const GridFrame& frame() const { return frame_; }
  // The highest crossing at 'cell' (the model's top seen from above); NaN when the line misses.
  double top(std::size_t cell) const;
  // The normal z of the facet at the top (0 when the line misses).
  double top_normal_z(std::size_t cell) const;
  // True when 'z' lies inside the solid at 'cell' (winding number: overlapping shells count once).
  bool inside(std::size_t cell, double z) const;
  // The material the planar layers 0..'home' leave at 'cell': the top of the highest layer j <=
  // home whose mid plane lies inside the solid (HeightField::kEmpty when none).
  float planar_top(std::size_t cell, const LayerPlan& layers, int home) const;

 private:
  struct Crossing {
    float z;
    float normal_z;  // > 0: entering when going down
  };
  GridFrame frame_;
  std::vector<std::size_t> begin_;  // crossings of cell c: [begin_[c], begin_[c + 1]), highest first
  std::vector<Crossing> crossings_;
};

}  // namespace nps::check
