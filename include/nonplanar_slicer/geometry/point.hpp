// Basic geometric types: 3D points in millimetres (double) and 2D points in scaled integers.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <polyclipping/clipper.hpp>

namespace nps {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;

// Integer coordinates for polygon work (Clipper): 1 unit = 1 micrometre.
using coord_t = ClipperLib::cInt;
using Point = ClipperLib::IntPoint;
constexpr double kUnitsPerMm = 1000.0;

inline coord_t scaled(double mm) { return static_cast<coord_t>(std::llround(mm * kUnitsPerMm)); }
inline double unscaled(coord_t units) { return static_cast<double>(units) / kUnitsPerMm; }
inline Point scaled_point(double x_mm, double y_mm) { return Point(scaled(x_mm), scaled(y_mm)); }
inline Vec2 unscaled_point(const Point& p) { return Vec2(unscaled(p.X), unscaled(p.Y)); }

struct BoundingBox3 {
  Vec3 min = Vec3::Constant(INFINITY);
  Vec3 max = Vec3::Constant(-INFINITY);
  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool empty() const { return !(min.x() <= max.x()); }
  Vec3 size() const { return max - min; }
};

}  // namespace nps
