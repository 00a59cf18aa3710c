// Tests that the printhead never meets printed material: nonplanar shells against the cone, travels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"
#include "support/mesh_models.hpp"
#include "reachability/sliced_part.hpp"

namespace nps {
namespace {

// The highest point printed so far in each square cell of the bed.
class HeightGrid {
 public:
  explicit HeightGrid(double cell_mm, double bed_mm = 200.0)
      : cell_(cell_mm), n_(static_cast<int>(bed_mm / cell_mm) + 1), z_(static_cast<std::size_t>(n_ * n_), -INFINITY) {}
  // Marks the points of segment a-b every 'step_mm'.
  void add_segment(const Vec3& a, const Vec3& b, double step_mm) {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).head<2>().norm() / step_mm)));
    for (int k = 0; k <= steps; ++k) add(a + (b - a) * (static_cast<double>(k) / steps));
  }
  void add(const Vec3& p) {
    const int i = index(p.head<2>());
    if (i < 0) return;
    double& z = z_[static_cast<std::size_t>(i)];
    if (z == -INFINITY) used_.push_back(i);
    z = std::max(z, p.z());
  }
  // The highest mark in the cells whose centre lies within 'radius_mm' of 'xy'.
  double max_near(const Vec2& xy, double radius_mm) const {
    double best = -INFINITY;
    const int r = static_cast<int>(std::ceil(radius_mm / cell_)) + 1;
    const int cx = static_cast<int>(xy.x() / cell_), cy = static_cast<int>(xy.y() / cell_);
    for (int y = std::max(0, cy - r); y <= std::min(n_ - 1, cy + r); ++y)
      for (int x = std::max(0, cx - r); x <= std::min(n_ - 1, cx + r); ++x)
        if ((centre(x, y) - xy).norm() <= radius_mm) best = std::max(best, z_[static_cast<std::size_t>(y * n_ + x)]);
    return best;
  }
  // Calls visit(nearest distance from 'xy' to the cell, the cell's height) for every marked cell.
  template <typename Visit>
  void for_each_marked(const Vec2& xy, Visit visit) const {
    for (int i : used_) {
      const Vec2 lo = Vec2(i % n_, i / n_) * cell_, hi = lo + Vec2::Constant(cell_);
      const Vec2 nearest = xy.cwiseMax(lo).cwiseMin(hi);
      visit((nearest - xy).norm(), z_[static_cast<std::size_t>(i)]);
    }
  }

 private:
  int index(const Vec2& xy) const {
    const int x = static_cast<int>(xy.x() / cell_), y = static_cast<int>(xy.y() / cell_);
    return x < 0 || y < 0 || x >= n_ || y >= n_ ? -1 : y * n_ + x;
  }
  Vec2 centre(int x, int y) const { return Vec2(x + 0.5, y + 0.5) * cell_; }
  double cell_;
  int n_;
  std::vector<double> z_;
  std::vector<int> used_;
};

struct ClearanceCase {
  std::string name;
  TriangleMesh mesh;
};

std::vector<ClearanceCase> clearance_cases() {
  return {{"slope beside post", models::make_slope_beside_post(5.0, 40.0, 5.0, 5.0, 30.0, 2.0)},
          {"dome under roof", models::make_dome_under_roof(60.0, 30.0, 4.0, 30, 3.0, 8.0, 3.0, 2.0)},
          {"5 degree box", models::make_tilted_box(40.0, 5.0, 5.0)},
          {"sphere cap block", models::make_sphere_cap_block(60.0, 30.0, 4.0, 30)},
          {"sin-cos waves", models::make_sincos_waves(40.0, 2.0, 5.0, 40.0, 40)},
          {"quarter sphere", models::make_quarter_sphere(20.0, 3800)}};
}

std::string describe(const Vec3& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

// True when 'p' lies in the projection (as found, before clipping) of a printed surface.
bool on_a_printed_surface(const SliceResult& result, const Vec3& p) {
  for (const NonplanarSurface& s : result.surfaces) {
    if (s.verdict != SurfaceVerdict::Rejected && contains(s.found_projection, scaled_point(p.x(), p.y()))) return true;
  }
  return false;
}

// Walks the toolpaths in print order; for each nonplanar point, the planar material printed
// before must stay outside the head's cone above it. Material under the printed surfaces'
// own projections is left out, as the method leaves it out: a surface within
// nonplanar_max_angle_deg and nonplanar_max_height_mm is reachable by definition (the nozzle's
// limits), the cone models the head against the rest of the part. As in the method, the cone's
// tip is the surface point over the shell (a lower shell runs its depth below it), and planar
// material may stand up to half a layer above the surface (the slice plane is the layer's
// middle). Returns the number of violations and the worst one (how far inside the cone, in mm).
std::size_t cone_violations(const SliceResult& result, const PrintConfig& c, std::string& worst) {
  const double tolerance_mm = 0.1;  // cells keep their highest point at their nearest corner: safe side
  const double inverse_tan = 1.0 / std::tan(c.printhead_cone_angle_deg * M_PI / 180.0);
  HeightGrid planar(1.0);
  std::size_t violations = 0;
  double deepest = 0.0;
  for (const LayerToolpaths& layer : result.toolpaths)
    for (const ExtrusionPath& path : layer.paths) {
      if (!path.nonplanar) {
        for (std::size_t i = 1; i < path.points.size(); ++i) {
          if (on_a_printed_surface(result, path.points[i - 1]) && on_a_printed_surface(result, path.points[i])) continue;
          planar.add_segment(path.points[i - 1], path.points[i], 0.25);
        }
        continue;
      }
      for (const Vec3& point : path.points) {
        const Vec3 p = point + Vec3(0, 0, path.surface_depth_mm);
        bool hit = false;
        planar.for_each_marked(p.head<2>(), [&](double distance, double z) {
          const double dz = z - p.z();
          if (dz <= c.layer_height_mm / 2 + 0.05 || dz > c.printhead_cone_height_mm) return;
          const double inside = dz * inverse_tan - tolerance_mm - distance;
          if (inside <= 0.0) return;
          hit = true;
          if (inside > deepest) {
            deepest = inside;
            worst = "nonplanar point " + describe(p) + " of layer " + std::to_string(layer.index) + ": material " +
                    std::to_string(dz) + " mm higher only " + std::to_string(distance) + " mm away (cone needs " +
                    std::to_string(dz * inverse_tan) + " mm)";
          }
        });
        violations += hit;
      }
    }
  return violations;
}

TEST(NonplanarHeadClearance, SlopeBesideATallPostIsNeverPrintedThroughThePost) {
  const PrintConfig config;
  const SliceResult result = Slicer(config).plan(models::make_slope_beside_post(5.0, 40.0, 5.0, 5.0, 30.0, 2.0));
  bool any_sloped = false;
  for (const NonplanarSurface& s : result.surfaces) {
    if (s.reason.rfind("flat", 0) == 0) continue;
    any_sloped = true;
    EXPECT_NE(s.verdict, SurfaceVerdict::Accepted) << "the post stands in the head's cone; reason: " << s.reason;
  }
  EXPECT_TRUE(any_sloped);
  std::string worst;
  EXPECT_EQ(cone_violations(result, config, worst), 0u) << "worst: " << worst;
}

TEST(NonplanarHeadClearance, NoNonplanarPointHasEarlierPlanarMaterialInsideItsHeadCone) {
  const PrintConfig config;
  for (const ClearanceCase& m : clearance_cases()) {
    SCOPED_TRACE(m.name);
    const SliceResult result = Slicer(config).plan(m.mesh);
    std::string verdicts;
    for (const NonplanarSurface& s : result.surfaces) verdicts += std::string(verdict_name(s.verdict)) + " (" + s.reason + ") ";
    std::string worst;
    EXPECT_EQ(cone_violations(result, config, worst), 0u) << "worst: " << worst << "; surfaces: " << verdicts;
  }
}

// Reads 'gcode' back; every travel, sampled every 0.1 mm, must stay above the extrusions
// printed before it within 0.2 mm in XY. Its two ends are left out: the nozzle sits there
// anyway, at the end of one path and the start of the next. Returns the violations and
// describes the worst. A move straight up or down is left out too: its lower end is where the
// nozzle prints, so it stands no deeper in the beads beside it than while printing there (a
// contoured bead of the same layer may rise beside a planar one by up to half a layer).
std::size_t travels_through_material(const std::string& gcode, std::string& worst) {
  const double radius_mm = 0.2, tolerance_mm = 0.02;
  HeightGrid printed(0.25);
  std::size_t violations = 0;
  double deepest = 0.0;
  for (const GcodeMove& m : read_gcode_text(gcode).moves) {
    if (m.is_extrusion) {
      printed.add_segment(m.from, m.to, 0.1);
      continue;
    }
    if (!m.is_travel || (m.to - m.from).head<2>().norm() < 1e-6) continue;
    const int steps = std::max(1, static_cast<int>(std::ceil(m.length_mm() / 0.1)));
    bool hit = false;
    for (int k = 1; k < steps; ++k) {
      const Vec3 p = m.from + (m.to - m.from) * (static_cast<double>(k) / steps);
      const double below = printed.max_near(p.head<2>(), radius_mm) - p.z();
      if (below <= tolerance_mm) continue;
      hit = true;
      if (below > deepest) {
        deepest = below;
        worst = "travel of line " + std::to_string(m.line) + " from " + describe(m.from) + " to " + describe(m.to) +
                " passes " + std::to_string(below) + " mm below printed material at " + describe(p);
      }
    }
    violations += hit;
  }
  return violations;
}

TEST(NonplanarHeadClearance, NoTravelMovesDownThroughPrintedMaterial) {
  const Slicer slicer{PrintConfig()};
  for (const ClearanceCase& m : clearance_cases()) {
    SCOPED_TRACE(m.name);
    SliceResult result = slicer.plan(m.mesh);
    std::ostringstream out;
    check::write_checked_gcode(slicer, result, out);
    std::string worst;
    EXPECT_EQ(travels_through_material(out.str(), worst), 0u) << "worst: " << worst;
  }
}

TEST(NonplanarHeadClearance, DomeUnderAnOverhangingRoofIsClippedAwayFromThePost) {
  const SliceResult result = Slicer(PrintConfig()).plan(models::make_dome_under_roof(60.0, 30.0, 4.0, 30, 3.0, 8.0, 3.0, 2.0));
  int domes = 0;
  for (const NonplanarSurface& s : result.surfaces) {
    if (s.reason.rfind("flat", 0) == 0) continue;
    ++domes;
    EXPECT_NE(s.verdict, SurfaceVerdict::Accepted) << "the post beside the dome is in the head's cone";
    EXPECT_EQ(s.reason.rfind("collision at layer", 0), 0u) << "reason: " << s.reason;
  }
  EXPECT_EQ(domes, 1) << "expected the dome as the only sloped candidate";
}

}  // namespace
}  // namespace nps
