// Rasterises facets onto cell centres to cast vertical rays through a mesh without asking the slicer.
#include "checker/mesh_columns.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nps::check {
namespace {

// Cell centres are tested a hair off the grid, so a centre on a shared edge counts for one facet.
const Vec2 kJitter(1.37e-7, 2.71e-7);

// Calls visit(cell, z) for every cell centre inside the XY projection of facet 'f'.
template <typename Visit>
void for_each_cell_in(const TriangleMesh& mesh, std::size_t f, const GridFrame& frame, Visit visit) {
  const Vec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
  const double full = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  if (std::abs(full) < 1e-14) return;
  int ix0, iy0, ix1, iy1;
  frame.cell_range(a.head<2>().cwiseMin(b.head<2>()).cwiseMin(c.head<2>()) - Vec2::Constant(1e-6),
                   a.head<2>().cwiseMax(b.head<2>()).cwiseMax(c.head<2>()) + Vec2::Constant(1e-6), ix0, iy0, ix1, iy1);
  const auto edge = [](const Vec3& o, const Vec3& u, const Vec2& p) {
    return (u.x() - o.x()) * (p.y() - o.y()) - (u.y() - o.y()) * (p.x() - o.x());
  };
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix) {
      const Vec2 p = frame.centre(ix, iy) + kJitter;
      const double l0 = edge(b, c, p) / full, l1 = edge(c, a, p) / full, l2 = edge(a, b, p) / full;
      if (l0 < 0.0 || l1 < 0.0 || l2 < 0.0) continue;
      visit(frame.index(ix, iy), l0 * a.z() + l1 * b.z() + l2 * c.z());
    }
}

}  // namespace

MeshColumns::MeshColumns(const TriangleMesh& mesh, const GridFrame& frame) : frame_(frame) {
  std::vector<std::size_t> count(frame.cell_count() + 1, 0);
  for (std::size_t f = 0; f < mesh.facet_count(); ++f)
    if (std::abs(mesh.facet_normals[f].z()) > 1e-9)
      for_each_cell_in(mesh, f, frame, [&](std::size_t cell, double) { ++count[cell]; });
  begin_.assign(frame.cell_count() + 1, 0);
  for (std::size_t c = 0; c < frame.cell_count(); ++c) begin_[c + 1] = begin_[c] + count[c];
  crossings_.resize(begin_.back());
  std::vector<std::size_t> next(begin_.begin(), begin_.end() - 1);
  for (std::size_t f = 0; f < mesh.facet_count(); ++f) {
    const double nz = mesh.facet_normals[f].z();
    if (std::abs(nz) > 1e-9)
      for_each_cell_in(mesh, f, frame, [&](std::size_t cell, double z) {
        crossings_[next[cell]++] = {static_cast<float>(z), static_cast<float>(nz)};
      });
  }
  for (std::size_t c = 0; c < frame.cell_count(); ++c)
    std::sort(crossings_.begin() + static_cast<std::ptrdiff_t>(begin_[c]),
              crossings_.begin() + static_cast<std::ptrdiff_t>(begin_[c + 1]),
              [](const Crossing& x, const Crossing& y) { return x.z > y.z; });
}

double MeshColumns::top(std::size_t cell) const {
  return begin_[cell] == begin_[cell + 1] ? std::numeric_limits<double>::quiet_NaN() : crossings_[begin_[cell]].z;
}

double MeshColumns::top_normal_z(std::size_t cell) const {
  return begin_[cell] == begin_[cell + 1] ? 0.0 : crossings_[begin_[cell]].normal_z;
}

bool MeshColumns::inside(std::size_t cell, double z) const {
  int winding = 0;
  for (std::size_t i = begin_[cell]; i < begin_[cell + 1] && crossings_[i].z > z; ++i)
    winding += crossings_[i].normal_z > 0 ? 1 : -1;
  return winding > 0;
}

float MeshColumns::planar_top(std::size_t cell, const LayerPlan& layers, int home) const {
  if (home < 0) return HeightField::kEmpty;
  const auto mid = [&](int j) { return layers.top_of(j) - 0.5 * layers.height_of(j); };
  // Walk the inside intervals from the top; within one, the highest mid plane below its top wins.
  int winding = 0;
  double interval_top = 0.0;
  for (std::size_t i = begin_[cell]; i < begin_[cell + 1]; ++i) {
    const double z = crossings_[i].z;
    const int before = winding;
    winding += crossings_[i].normal_z > 0 ? 1 : -1;
    if (before <= 0 && winding > 0) interval_top = z;
    if (!(before > 0 && winding <= 0)) continue;
    // Inside from 'z' up to 'interval_top'.
    const double hi = std::min(interval_top, mid(home));
    int j = home;
    if (hi < mid(home))
      j = std::min(home, std::max(0, static_cast<int>(std::floor(
                                         (hi - layers.first_layer_height_mm) / layers.layer_height_mm + 0.5))));
    while (j >= 0 && mid(j) > hi) --j;
    if (j >= 0 && mid(j) >= z) return static_cast<float>(layers.top_of(j));
  }
  return HeightField::kEmpty;
}

}  // namespace nps::check
