// The upward facets of a mesh in a uniform XY grid, for Z contouring (private to nonplanar/).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "nonplanar_slicer/geometry/point.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps {

// Answers: the lowest upward facet above a height at a point, and which facets a segment
// crosses within a slab of heights.
class ModelTops {
 public:
  // Keeps a reference to the mesh's vertices: 'mesh' must outlive it.
  explicit ModelTops(const TriangleMesh& mesh);

  // A facet the segment a + t (b - a) crosses within a slab, and over which t.
  struct Crossing {
    std::uint32_t facet;
    double t_lo, t_hi;
  };

  // The lowest upward facet over 'xy' from 'z_from' up to 'z_to' (NaN: none). Most points lie
  // in cells whose facets are all above or all below the slab: those cost one comparison.
  double lowest_within(const Vec2& xy, double z_from, double z_to) const;

  // The facets the segment a + t (b - a), 0 <= t <= 1, crosses between the two heights, each
  // with its span of t (in order of t_lo), and the span of them all, [t_lo, t_hi] (false: none
  // anywhere). Outside it no point of the segment has a facet in the slab. Errs wide: facets
  // count a little beyond their edges and heights, as lowest_within's do.
  bool slab_crossings(const Vec2& a, const Vec2& b, double z_from, double z_to, std::vector<Crossing>& crossings,
                      double& t_lo, double& t_hi) const;

  // lowest_within for the point 'xy' at 't' of a segment, from its slab_crossings: the same
  // answer, as every facet over the point within the slab is among them. Asked for rising t,
  // 'first' skips the crossings that ended before.
  double lowest_crossing(const std::vector<Crossing>& crossings, std::size_t& first, double t, const Vec2& xy,
                         double z_from, double z_to) const;

 private:
  // The corners stay in the mesh: copies of them held the 1,000,000-facet quarter sphere's
  // contoured planar slice at 213 MiB, not 159.
  struct Facet {
    std::array<std::uint32_t, 3> corner{};
    double inverse_area = 0.0;
    double z_min = 0.0, z_max = 0.0;
  };
  // A facet in a cell, with its heights: the cells' lists are scanned without touching the facets.
  struct Entry {
    float z_min, z_max;
    std::uint32_t facet;
  };
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  template <typename Visit>
  void for_each_cell_of_each_facet(Visit visit) const;
  // Lowers 'best' to the top of facet 'f' over 'xy' when that lies from 'z_from' up to 'best'.
  bool lower_top(const Facet& f, const Vec2& xy, double z_from, double& best) const;
  // The part [lo, hi] of a + t (b - a) over which 'f' lies between the heights (false: none).
  bool span_over(const Facet& f, const Vec2& a, const Vec2& b, double z_from, double z_to, double& lo,
                 double& hi) const;
  const Vec3& corner(const Facet& f, int k) const { return vertices_[f.corner[static_cast<std::size_t>(k)]]; }
  static double cross(const Vec3& o, const Vec3& u, const Vec2& v) {
    return (u.x() - o.x()) * (v.y() - o.y()) - (u.y() - o.y()) * (v.x() - o.x());
  }
  int clamp_x(double x) const;
  int clamp_y(double y) const;
  int clamp_row(double grid_y) const;
  std::size_t cell(int x, int y) const { return static_cast<std::size_t>(y) * nx_ + x; }

  const std::vector<Vec3>& vertices_;
  std::vector<Facet> facets_;
  Vec2 origin_ = Vec2::Zero();
  double cell_mm_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> start_;  // per cell: its first entry (and one past the last cell's)
  std::vector<Entry> entries_;
  std::vector<std::pair<double, double>> z_range_;  // per cell: lowest and highest z of its facets
};

}  // namespace nps
