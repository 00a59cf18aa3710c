// The model's exact top at any (x, y): a vertical ray from above against the upward facets, through a bin index of its own.
#pragma once

#include <vector>

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps::check {

class MeshTopProbe {
 public:
  explicit MeshTopProbe(const TriangleMesh& mesh, double bin_mm = 1.0);
  // The highest point of an upward facet over 'xy', NaN when none covers it.
  double top(const Vec2& xy) const;

 private:
  const TriangleMesh& mesh_;
  Vec2 origin_ = Vec2::Zero();
  double bin_mm_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<std::size_t>> bins_;
};

}  // namespace nps::check
