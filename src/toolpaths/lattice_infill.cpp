// Gyroid and honeycomb infill: the lattice as polylines over the area's box, clipped by Clipper.
#include "nonplanar_slicer/toolpaths/lattice_infill.hpp"

#include <algorithm>
#include <cmath>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
// Length of the gyroid's cut per unit area at period 2 pi, averaged over the period in z
// (numerically, 512 heights; 0.3675 at the least, 0.4667 at the most).
constexpr double kGyroidLengthPerArea = 0.39131;
// Points per period along a gyroid wave: the chords then stay within about 0.05 mm of the
// curve at 20 % (PrusaSlicer allows its gyroid 0.2 mm), and the G-code stays small.
constexpr int kGyroidSamplesPerPeriod = 10;

// The area's box in the frame turned by -'angle_rad' (where the lattice is axis-aligned).
struct TurnedFrame {
  double c, s;
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  TurnedFrame(const ExPolygons& area, double angle_rad) : c(std::cos(angle_rad)), s(std::sin(angle_rad)) {
    for (const ExPolygon& e : area) {
      for (const Point& p : e.contour) {
        const double x = c * p.X + s * p.Y, y = -s * p.X + c * p.Y;
        min_x = std::min(min_x, x);
        max_x = std::max(max_x, x);
        min_y = std::min(min_y, y);
        max_y = std::max(max_y, y);
      }
    }
  }
  bool empty() const { return !(min_x <= max_x); }
  Point to_bed(double x, double y) const {
    return Point(static_cast<coord_t>(std::llround(c * x - s * y)), static_cast<coord_t>(std::llround(s * x + c * y)));
  }
};

// One wave of the gyroid's cut: the coordinate b as a function of a, on branch 'sign', shifted
// by k periods. 'swapped' solves for x given y (the cut at heights where sin z dominates).
double gyroid_wave(double a, double z, int sign, long k, bool swapped) {
  // A cos b + B sin b = C, i.e. R cos(b - phi) = C.
  const double A = swapped ? std::sin(z) : std::sin(a);
  const double B = swapped ? std::cos(a) : std::cos(z);
  const double C = swapped ? -std::cos(z) * std::sin(a) : -std::sin(z) * std::cos(a);
  const double R = std::hypot(A, B);
  double phi = std::atan2(B, A);
  // With A < 0 for all a (swapped, sin z < 0), atan2 would jump by 2 pi where B changes sign.
  if (swapped && A < 0.0 && phi < 0.0) phi += kTwoPi;
  return phi + sign * std::acos(std::clamp(C / R, -1.0, 1.0)) + kTwoPi * static_cast<double>(k);
}

}  // namespace

Polylines gyroid_lines(const ExPolygons& area, double z_mm, double density, coord_t solid_spacing,
                       double angle_deg) {
  const TurnedFrame frame(area, angle_deg * M_PI / 180.0);
  if (frame.empty() || density <= 0.0) return {};
  // Scaled units per gyroid unit: length per area is then kGyroidLengthPerArea / scale.
  const double scale = kGyroidLengthPerArea * static_cast<double>(solid_spacing) / density;
  const double z = z_mm * kUnitsPerMm / scale;
  // Where |cos z| >= |sin z| the cut is a set of waves y(x) across the whole box, else x(y).
  const bool swapped = std::abs(std::cos(z)) < std::abs(std::sin(z));
  const double a_min = (swapped ? frame.min_y : frame.min_x) / scale, a_max = (swapped ? frame.max_y : frame.max_x) / scale;
  const double b_min = (swapped ? frame.min_x : frame.min_y) / scale, b_max = (swapped ? frame.max_x : frame.max_y) / scale;
  const double step = kTwoPi / kGyroidSamplesPerPeriod;
  const long first_a = static_cast<long>(std::floor(a_min / step)) - 1;
  const long last_a = static_cast<long>(std::ceil(a_max / step)) + 1;
  const long first_k = static_cast<long>(std::floor(b_min / kTwoPi)) - 1;
  const long last_k = static_cast<long>(std::ceil(b_max / kTwoPi)) + 1;
  Polylines lines;
  for (long k = first_k; k <= last_k; ++k) {
    for (int sign : {1, -1}) {
      Polyline wave;
      wave.reserve(static_cast<std::size_t>(last_a - first_a + 1));
      for (long i = first_a; i <= last_a; ++i) {
        const double a = step * static_cast<double>(i);
        const double b = gyroid_wave(a, z, sign, k, swapped);
        wave.push_back(swapped ? frame.to_bed(b * scale, a * scale) : frame.to_bed(a * scale, b * scale));
      }
      lines.push_back(std::move(wave));
    }
  }
  return intersection_pl(lines, area);
}

Polylines honeycomb_lines(const ExPolygons& area, double density, coord_t solid_spacing, double angle_deg) {
  const TurnedFrame frame(area, angle_deg * M_PI / 180.0);
  if (frame.empty() || density <= 0.0) return {};
  // Cells with pointed tops: side a, width w = sqrt(3) a, rows 1.5 a apart, odd rows shifted
  // by w / 2. Per cell: three sides of length a (each side is shared by two cells).
  const double side = 2.0 * static_cast<double>(solid_spacing) / (std::sqrt(3.0) * density);
  const double width = std::sqrt(3.0) * side;
  const double row_height = 1.5 * side;
  const long first_row = static_cast<long>(std::floor(frame.min_y / row_height)) - 1;
  const long last_row = static_cast<long>(std::ceil(frame.max_y / row_height)) + 1;
  const long first_column = static_cast<long>(std::floor(frame.min_x / width)) - 1;
  const long last_column = static_cast<long>(std::ceil(frame.max_x / width)) + 1;
  Polylines lines;
  for (long row = first_row; row <= last_row; ++row) {
    const double centre_y = static_cast<double>(row) * row_height;
    const double shift = (row % 2 != 0) ? 0.5 * width : 0.0;
    // The zig-zag over the cells' upper slanted sides: side corners at centre + a / 2, tops at
    // centre + a (the lower slanted sides of the next row).
    Polyline zig_zag;
    for (long column = first_column; column <= last_column; ++column) {
      const double centre_x = static_cast<double>(column) * width + shift;
      zig_zag.push_back(frame.to_bed(centre_x - 0.5 * width, centre_y + 0.5 * side));
      zig_zag.push_back(frame.to_bed(centre_x, centre_y + side));
    }
    lines.push_back(std::move(zig_zag));
    // The vertical sides, at the left of each cell.
    for (long column = first_column; column <= last_column; ++column) {
      const double x = static_cast<double>(column) * width + shift - 0.5 * width;
      lines.push_back({frame.to_bed(x, centre_y - 0.5 * side), frame.to_bed(x, centre_y + 0.5 * side)});
    }
  }
  return intersection_pl(lines, area);
}

}  // namespace nps
