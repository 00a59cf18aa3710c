// Bead support replay: each bead is judged against what was deposited before it, then deposited itself.
#include "checker/bead_support.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace nps::check {
namespace {

enum class BeadKind { Wall, Support, Other };

BeadKind kind_of(const MoveList& moves, const Move& m) {
  if (m.role < 0) return BeadKind::Other;
  const std::string& role = moves.roles[static_cast<std::size_t>(m.role)];
  if (role == "External perimeter" || role == "Perimeter" || role == "Overhang perimeter") return BeadKind::Wall;
  if (role.rfind("Support material", 0) == 0) return BeadKind::Support;
  return BeadKind::Other;
}

class BeadReplay {
 public:
  BeadReplay(const GridFrame& frame, const BeadSupportOptions& o)
      : frame_(frame), o_(o), top_(frame.cell_count(), kNone), support_(frame.cell_count(), 0) {}

  void replay(const MoveList& moves, BeadSupportReport& report) {
    for (const Move& m : moves.moves) {
      if (!m.extrusion) continue;
      const BeadKind kind = kind_of(moves, m);
      const std::string role = m.role >= 0 ? moves.roles[static_cast<std::size_t>(m.role)] : "";
      const double length = (m.to - m.from).norm();
      const int steps = std::max(1, static_cast<int>(std::ceil(length / o_.sample_step_mm)));
      Worst drop, z_gap, xy_gap;
      for (int k = 0; k < steps; ++k) {
        const Vec3 p = m.from + (m.to - m.from) * ((k + 0.5) / steps);
        const double height = bead_height(m, p.z(), kind);
        if (kind == BeadKind::Wall) {
          ++report.wall_samples;
          if (judge_wall(p, height, 0.5 * m.width_mm, drop)) ++report.wall_samples_on_air;
        }
        if (kind == BeadKind::Support) ++report.support_samples;
        judge_gaps(p, height, 0.5 * m.width_mm, kind == BeadKind::Support, z_gap, xy_gap);
      }
      if (kind == BeadKind::Support) {
        const double height = bead_height(m, m.to.z(), kind);
        report.support_mm3 += m.width_mm * height * (m.to - m.from).head<2>().norm();
      }
      record(drop, m, role, report.unsupported_walls);
      record(z_gap, m, role, report.z_gap_faults);
      record(xy_gap, m, role, report.xy_gap_faults);
      deposit(m, kind == BeadKind::Support);
    }
  }

 private:
  static constexpr float kNone = -1e30f;

  // The bead's height at 'z' as the G-code says (;HEIGHT:), else from the layer plan. A part's
  // bead of a planar layer that leaves the layer's top plane (Z contouring moves it by up to half
  // a layer) still fills down to the layer's bottom: its height is the nozzle's above that.
  double bead_height(const Move& m, double z, BeadKind kind) const {
    if (kind != BeadKind::Support && m.surface < 0 && m.layer_height_mm > 0.0 &&
        std::abs(z - m.layer_z_mm) <= 0.5 * m.layer_height_mm + o_.tolerance_mm)
      return z - (m.layer_z_mm - m.layer_height_mm);
    if (m.height_mm > 0.0) return m.height_mm;
    return z <= o_.first_layer_height_mm + 1e-6 ? o_.first_layer_height_mm : o_.layer_height_mm;
  }

  template <typename Visit>
  void for_cells_near(const Vec3& p, double radius, Visit visit) const {
    int ix0, iy0, ix1, iy1;
    const Vec2 c = p.head<2>();
    frame_.cell_range(c - Vec2::Constant(radius), c + Vec2::Constant(radius), ix0, iy0, ix1, iy1);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        if ((frame_.centre(ix, iy) - c).squaredNorm() <= radius * radius) visit(frame_.index(ix, iy));
      }
  }

  // The worst fault of a move: the largest drop, the smallest gap.
  struct Worst {
    bool found = false;
    double gap_mm = 0.0;
    Vec3 at = Vec3::Zero();
  };
  static void worse(Worst& fault, const Vec3& p, double gap, bool larger_is_worse) {
    if (!fault.found || (larger_is_worse ? gap > fault.gap_mm : gap < fault.gap_mm)) {
      fault = {true, gap, p};
    }
  }

  // True when the wall at 'p' has nothing under it within max_drop_layers.
  bool judge_wall(const Vec3& p, double height, double radius, Worst& drop) const {
    double highest = 0.0;  // the bed
    // Half a cell wider: a bead overlapping its neighbour by less than a cell still touches it.
    for_cells_near(p, radius + 0.5 * frame_.cell_mm, [&](std::size_t cell) { highest = std::max(highest, static_cast<double>(top_[cell])); });
    const double fall = p.z() - highest;
    if (fall <= o_.max_drop_layers * o_.layer_height_mm + o_.tolerance_mm || p.z() <= height + o_.tolerance_mm) return false;
    worse(drop, p, fall, true);
    return true;
  }

  void judge_gaps(const Vec3& p, double height, double radius, bool is_support, Worst& z_gap,
                  Worst& xy_gap) const {
    const double bottom = p.z() - height;
    // Straight under the bead: support over part, or part over support, leaves the z gap.
    for_cells_near(p, std::max(0.0, radius - frame_.cell_mm), [&](std::size_t cell) {
      if (top_[cell] == kNone || (support_[cell] != 0) == is_support) return;
      const double gap = bottom - top_[cell];
      if (gap > -height + o_.tolerance_mm && gap < o_.z_distance_mm - o_.tolerance_mm) worse(z_gap, p, gap, false);
    });
    // Beside it, at its own height: the other kind within the xy gap.
    for_cells_near(p, radius + o_.xy_distance_mm - o_.tolerance_mm, [&](std::size_t cell) {
      if (top_[cell] == kNone || (support_[cell] != 0) == is_support) return;
      if (top_[cell] <= bottom + o_.tolerance_mm) return;
      const double gap = std::max(0.0, (frame_.centre(cell) - p.head<2>()).norm() - radius);
      worse(xy_gap, p, gap, false);
    });
  }

  void deposit(const Move& m, bool is_support) {
    const double radius = 0.5 * m.width_mm;
    const Vec2 a = m.from.head<2>(), d = m.to.head<2>() - a;
    const double len2 = d.squaredNorm();
    const double length = std::sqrt(len2);
    const int chunks = std::max(1, static_cast<int>(std::ceil(length)));
    for (int k = 0; k < chunks; ++k) {
      const Vec2 p = a + d * (static_cast<double>(k) / chunks), q = a + d * (static_cast<double>(k + 1) / chunks);
      int ix0, iy0, ix1, iy1;
      frame_.cell_range(p.cwiseMin(q) - Vec2::Constant(radius), p.cwiseMax(q) + Vec2::Constant(radius), ix0, iy0, ix1, iy1);
      for (int iy = iy0; iy <= iy1; ++iy)
        for (int ix = ix0; ix <= ix1; ++ix) {
          const Vec2 c = frame_.centre(ix, iy);
          const double t = len2 > 0.0 ? std::clamp((c - a).dot(d) / len2, 0.0, 1.0) : 0.0;
          if ((a + t * d - c).squaredNorm() > radius * radius) continue;
          const std::size_t cell = frame_.index(ix, iy);
          const float z = static_cast<float>(m.from.z() + t * (m.to.z() - m.from.z()));
          if (z > top_[cell]) {
            top_[cell] = z;
            support_[cell] = is_support ? 1 : 0;
          }
        }
    }
  }

  static void record(const Worst& fault, const Move& m, const std::string& role, std::vector<BeadFault>& out) {
    if (!fault.found) return;
    BeadFault f;
    f.line = m.line;
    f.role = role;
    f.at = fault.at;
    f.gap_mm = fault.gap_mm;
    out.push_back(f);
  }

  const GridFrame& frame_;
  const BeadSupportOptions& o_;
  std::vector<float> top_;
  std::vector<char> support_;
};

}  // namespace

std::string BeadFault::describe() const {
  std::ostringstream out;
  out.precision(4);
  out << role << " of line " << line << " at (" << at.x() << ", " << at.y() << ", " << at.z() << "): " << gap_mm << " mm";
  return out.str();
}

BeadSupportReport check_bead_support(const MoveList& moves, const GridFrame& frame, const BeadSupportOptions& options) {
  BeadSupportReport report;
  BeadReplay(frame, options).replay(moves, report);
  return report;
}

}  // namespace nps::check
