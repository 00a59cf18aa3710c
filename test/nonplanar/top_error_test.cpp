// Tests of how well the printed top follows the model's top, nonplanar against planar, and volumes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "support/mesh_models.hpp"
#include "reachability/sliced_part.hpp"

namespace nps {
namespace {

constexpr double kCellMm = 0.25;

TriangleMesh placed(TriangleMesh mesh, const PrintConfig& c) {
  place_part(mesh, c);
  return mesh;
}

// The highest upward facet of 'mesh' over 'xy' (NaN when none covers it).
double model_top(const TriangleMesh& mesh, const Vec2& xy) {
  double best = -INFINITY;
  for (std::size_t f = 0; f < mesh.facet_count(); ++f) {
    if (mesh.facet_normals[f].z() <= 1e-6) continue;
    const Vec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
    const auto cross = [](const Vec3& o, const Vec3& u, const Vec2& v) {
      return (u.x() - o.x()) * (v.y() - o.y()) - (u.y() - o.y()) * (v.x() - o.x());
    };
    const double full = cross(a, b, c.head<2>());
    const double l0 = cross(b, c, xy) / full, l1 = cross(c, a, xy) / full, l2 = cross(a, b, xy) / full;
    if (l0 < -1e-9 || l1 < -1e-9 || l2 < -1e-9) continue;
    best = std::max(best, l0 * a.z() + l1 * b.z() + l2 * c.z());
  }
  return best > -INFINITY ? best : std::numeric_limits<double>::quiet_NaN();
}

// The top of the highest extrusion over each 0.25 mm cell (a cell is under a bead when its
// centre lies within half the line width of the path).
class PrintedTop {
 public:
  PrintedTop(const SliceResult& result) : origin_(result.part_bounds.min.head<2>() - Vec2(2, 2)) {
    const Vec2 span = result.part_bounds.max.head<2>() - result.part_bounds.min.head<2>() + Vec2(4, 4);
    nx_ = static_cast<int>(span.x() / kCellMm) + 1;
    ny_ = static_cast<int>(span.y() / kCellMm) + 1;
    z_.assign(static_cast<std::size_t>(nx_ * ny_), -INFINITY);
    for (const LayerToolpaths& layer : result.toolpaths)
      for (const ExtrusionPath& path : layer.paths)
        for (std::size_t i = 1; i < path.points.size(); ++i) add(path.points[i - 1], path.points[i], 0.5 * path.width_mm);
  }
  double at(const Vec2& xy) const {
    const int ix = static_cast<int>((xy.x() - origin_.x()) / kCellMm), iy = static_cast<int>((xy.y() - origin_.y()) / kCellMm);
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return -INFINITY;
    return z_[static_cast<std::size_t>(iy * nx_ + ix)];
  }

 private:
  void add(const Vec3& a, const Vec3& b, double radius) {
    const Vec2 lo = a.head<2>().cwiseMin(b.head<2>()) - Vec2::Constant(radius);
    const Vec2 hi = a.head<2>().cwiseMax(b.head<2>()) + Vec2::Constant(radius);
    const Vec2 d = (b - a).head<2>();
    const double len2 = d.squaredNorm();
    for (int iy = std::max(0, int((lo.y() - origin_.y()) / kCellMm)); iy <= std::min(ny_ - 1, int((hi.y() - origin_.y()) / kCellMm)); ++iy)
      for (int ix = std::max(0, int((lo.x() - origin_.x()) / kCellMm)); ix <= std::min(nx_ - 1, int((hi.x() - origin_.x()) / kCellMm)); ++ix) {
        const Vec2 c = origin_ + Vec2(ix + 0.5, iy + 0.5) * kCellMm;
        const double t = len2 > 0 ? std::clamp((c - a.head<2>()).dot(d) / len2, 0.0, 1.0) : 0.0;
        if ((a.head<2>() + t * d - c).norm() > radius) continue;
        double& z = z_[static_cast<std::size_t>(iy * nx_ + ix)];
        z = std::max(z, a.z() + t * (b.z() - a.z()));
      }
  }
  Vec2 origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<double> z_;
};

struct TopError {
  double mean_mm = 0.0;
  double max_mm = 0.0;
  std::size_t samples = 0;
};

// Mean |printed top - model top| over the cell centres inside 'region'.
TopError top_error(const SliceResult& result, const TriangleMesh& mesh, const ExPolygons& region) {
  const PrintedTop printed(result);
  TopError e;
  const BoundingBox3& b = result.part_bounds;
  double sum = 0.0;
  for (double y = b.min.y() + 0.5 * kCellMm; y < b.max.y(); y += kCellMm)
    for (double x = b.min.x() + 0.5 * kCellMm; x < b.max.x(); x += kCellMm) {
      if (!contains(region, scaled_point(x, y))) continue;
      const double model = model_top(mesh, Vec2(x, y)), top = printed.at(Vec2(x, y));
      if (std::isnan(model) || !std::isfinite(top)) continue;
      sum += std::abs(top - model);
      e.max_mm = std::max(e.max_mm, std::abs(top - model));
      ++e.samples;
    }
  e.mean_mm = e.samples ? sum / static_cast<double>(e.samples) : NAN;
  return e;
}

// The projections printed nonplanar (accepted surfaces, and what a clip kept), 1 mm in from
// their borders (walls, perimeter corners).
ExPolygons accepted_region(const SliceResult& result) {
  ExPolygons region;
  for (const NonplanarSurface& s : result.surfaces)
    if (s.verdict == SurfaceVerdict::Accepted || s.verdict == SurfaceVerdict::Clipped)
      region.insert(region.end(), s.projection.begin(), s.projection.end());
  return offset_ex(union_ex(region), -scaled(1.0));
}

struct TopCase {
  std::string name;
  TriangleMesh mesh;
};

std::vector<TopCase> top_cases() {
  return {{"5 degree box", models::make_tilted_box(40.0, 5.0, 5.0)},
          {"10 degree ramp", models::make_ramp(10.0, 20.0, 20.0, 2.0)},
          {"sphere cap block", models::make_sphere_cap_block(60.0, 30.0, 4.0, 30)},
          {"sin-cos waves", models::make_sincos_waves(40.0, 2.0, 5.0, 40.0, 40)}};
}

TEST(NonplanarTopError, PrintedTopFollowsTheModelTopFarCloserThanPlanarStairSteps) {
  PrintConfig nonplanar_config, planar_config;
  planar_config.nonplanar_layers = false;
  planar_config.z_contouring = false;  // the stair steps themselves
  for (const TopCase& m : top_cases()) {
    SCOPED_TRACE(m.name);
    const TriangleMesh mesh = placed(m.mesh, nonplanar_config);
    const SliceResult nonplanar = Slicer(nonplanar_config).plan(m.mesh);
    const SliceResult planar = Slicer(planar_config).plan(m.mesh);
    const ExPolygons region = accepted_region(nonplanar);
    std::string verdicts;
    for (const NonplanarSurface& s : nonplanar.surfaces) verdicts += "\n  surface: " + s.reason;
    ASSERT_GT(area_mm2(region), 0.0) << "no surface printed nonplanar to measure on" << verdicts;
    const TopError np = top_error(nonplanar, mesh, region), pl = top_error(planar, mesh, region);
    ASSERT_GT(np.samples, 100u);
    const double ratio = np.mean_mm / pl.mean_mm;
    std::cout << "[ measured ] " << m.name << ": mean top error nonplanar " << np.mean_mm << " mm (max " << np.max_mm
              << "), planar " << pl.mean_mm << " mm (max " << pl.max_mm << "), ratio " << ratio << ", " << np.samples
              << " samples\n";
    ::testing::Test::RecordProperty(m.name + " nonplanar mean top error mm", std::to_string(np.mean_mm));
    ::testing::Test::RecordProperty(m.name + " planar mean top error mm", std::to_string(pl.mean_mm));
    EXPECT_LT(np.mean_mm, 0.02) << "mean error of the nonplanar top against the model";
    EXPECT_LT(ratio, 0.5) << "nonplanar " << np.mean_mm << " mm against planar " << pl.mean_mm << " mm";
  }
}

double extruded_volume_mm3(const Slicer& slicer, SliceResult& result) {
  std::ostringstream out;
  check::write_checked_gcode(slicer, result, out);
  return result.gcode.filament_volume_mm3;
}

// Slices every top case nonplanar and planar with 'infill_density_percent', prints the extruded
// volumes ('label' names the run) and expects them within 'tolerance' of each other.
void expect_volumes_close(double infill_density_percent, double tolerance, const std::string& label) {
  PrintConfig nonplanar_config;
  nonplanar_config.infill_density_percent = infill_density_percent;
  PrintConfig planar_config = nonplanar_config;
  planar_config.nonplanar_layers = false;
  const Slicer nonplanar_slicer(nonplanar_config), planar_slicer(planar_config);
  for (const TopCase& m : top_cases()) {
    SCOPED_TRACE(m.name);
    SliceResult nonplanar = nonplanar_slicer.plan(m.mesh), planar = planar_slicer.plan(m.mesh);
    const double np = extruded_volume_mm3(nonplanar_slicer, nonplanar), pl = extruded_volume_mm3(planar_slicer, planar);
    const double difference = (np - pl) / pl;
    std::cout << "[ measured ] " << m.name << label << ": extruded volume nonplanar " << np << " mm3, planar " << pl
              << " mm3, difference " << 100.0 * difference << " % (mesh " << m.mesh.volume() << " mm3)\n";
    ::testing::Test::RecordProperty(m.name + label + " volume difference percent", std::to_string(100.0 * difference));
    EXPECT_LT(std::abs(difference), tolerance) << "nonplanar " << np << " mm3 against planar " << pl << " mm3";
  }
}

// At 20 % infill the planar slice prints each shallow step's top as walls with a gap beside
// them, where the nonplanar stack prints a whole solid top shell (2-7 % more), and the layers
// stepping up under the stack print solid infill under the walls of the layer above, which
// would stand on sparse infill (2-5 % more; 4.6-12.4 % in all on these four). Gross double or
// missing material would show far above that, and the 100 % test below holds it to 5 %.
TEST(NonplanarTopError, SparseNonplanarSliceExtrudesWithinFifteenPercentOfThePlanarSlice) {
  expect_volumes_close(PrintConfig().infill_density_percent, 0.15, "");
}

// With 100 % infill both slices are solid throughout, so any difference is material the
// nonplanar stack adds twice (overlap with the planar layers) or leaves out (gaps).
TEST(NonplanarTopError, SolidNonplanarSliceExtrudesWithinFivePercentOfTheSolidPlanarSlice) {
  expect_volumes_close(100.0, 0.05, " at 100 % infill");
}

}  // namespace
}  // namespace nps
