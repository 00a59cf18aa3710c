// G-code replay: beads go onto a height field as they are extruded, the head (cone, URDF links) is tested before each move deposits.
#include "checker/gcode_replay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "checker/head_contact.hpp"

namespace nps::check {
namespace {

std::string point_text(const Vec3& p) {
  std::ostringstream out;
  out.precision(4);
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

void deposit(Replay& r, const Move& m, double kept_margin_mm) {
  const GridFrame& f = r.printed.frame();
  const bool top_shell = m.surface >= 0 && m.depth_mm <= 1e-9;
  const double radius = 0.5 * m.width_mm, reach = radius + (top_shell ? kept_margin_mm : 0.0);
  const Vec2 a = m.from.head<2>(), b = m.to.head<2>(), d = b - a;
  const double len2 = d.squaredNorm();
  // Chunks of about 1 mm, each with its own box of cells: a diagonal line's whole box would be
  // mostly empty. Cells in two boxes are visited twice, which changes nothing.
  const int chunks = std::max(1, static_cast<int>(std::ceil(std::sqrt(len2))));
  for (int k = 0; k < chunks; ++k) {
    const Vec2 p = a + d * (static_cast<double>(k) / chunks), q = a + d * (static_cast<double>(k + 1) / chunks);
    int ix0, iy0, ix1, iy1;
    f.cell_range(p.cwiseMin(q) - Vec2::Constant(reach), p.cwiseMax(q) + Vec2::Constant(reach), ix0, iy0, ix1, iy1);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        const Vec2 c = f.centre(ix, iy);
        const double t = len2 > 0.0 ? std::clamp((c - a).dot(d) / len2, 0.0, 1.0) : 0.0;
        const double distance2 = (a + t * d - c).squaredNorm();
        if (distance2 > reach * reach) continue;
        const std::size_t cell = f.index(ix, iy);
        if (top_shell) r.kept_surface[cell] = m.surface;
        if (distance2 > radius * radius) continue;
        if (r.printed.raise(ix, iy, m.from.z() + t * (m.to.z() - m.from.z()))) {
          r.top_line[cell] = m.line;
          r.top_surface[cell] = m.surface;
        }
        if (top_shell) r.visible_surface[cell] = m.surface;
      }
  }
}

}  // namespace

std::string Collision::describe() const {
  std::ostringstream out;
  out.precision(4);
  out << (travel ? "travel" : "extrusion") << " of line " << line;
  if (!role.empty()) out << " (" << role << ")";
  if (move_surface >= 0) out << " on surface " << move_surface << " depth " << move_depth_mm;
  out << ": tip " << point_text(tip) << ", material " << point_text(contact) << " of line " << contact_line;
  if (contact_surface >= 0) out << " (surface " << contact_surface << ")";
  if (part == "cone")
    out << " is " << penetration_mm << " mm into the cone (" << horizontal_mm << " mm horizontally)";
  else
    out << " is " << penetration_mm << " mm into link '" << part << "' (" << horizontal_mm << " mm from the tip)";
  return out.str();
}

GridFrame frame_for(const MoveList& moves, const Vec2& also_lo, const Vec2& also_hi, double cell_mm) {
  Vec2 lo = also_lo, hi = also_hi;
  double widest = 0.0;
  for (const Move& m : moves.moves) {
    if (!m.extrusion) continue;
    lo = lo.cwiseMin(m.from.head<2>()).cwiseMin(m.to.head<2>());
    hi = hi.cwiseMax(m.from.head<2>()).cwiseMax(m.to.head<2>());
    widest = std::max(widest, m.width_mm);
  }
  return GridFrame::covering(lo, hi, widest + 2.0 * cell_mm, cell_mm);
}

Replay replay_moves(const MoveList& moves, const CheckOptions& o, const GridFrame& frame) {
  Replay r(frame);
  r.top_line.assign(frame.cell_count(), 0);
  r.top_surface.assign(frame.cell_count(), -1);
  r.visible_surface.assign(frame.cell_count(), -1);
  r.kept_surface.assign(frame.cell_count(), -1);
  const double tan_angle = std::tan(o.cone.angle_deg * M_PI / 180.0);
  const HeadUnderside* head = o.head.get();
  // The lowest the head reaches below the tip's height (0 for the cone, whose apex is the tip).
  double lowest = std::numeric_limits<double>::infinity();
  if (o.cone_judges) lowest = 0.0;
  if (head) lowest = std::min(lowest, head->lowest());
  bool first = true;
  for (const Move& m : moves.moves) {
    (m.extrusion ? r.extrusions : r.travels) += 1;
    const double reach = std::max((m.to - m.from).head<2>().norm(), std::abs(m.to.z() - m.from.z()));
    const int steps = std::max(1, static_cast<int>(std::ceil(reach / o.sample_step_mm)));
    Collision worst;
    // No sample of a move whose head stays above all material can meet any (planar layers, lifts).
    const bool clear_above = static_cast<double>(r.printed.highest()) - std::min(m.from.z(), m.to.z()) - lowest <=
                             o.min_penetration_mm;
    if (clear_above) r.samples += static_cast<std::size_t>(steps + (first ? 1 : 0));
    for (int k = first ? 0 : 1; !clear_above && k <= steps; ++k) {
      const Vec3 tip = m.from + (m.to - m.from) * (static_cast<double>(k) / steps);
      ++r.samples;
      const double floor = std::max(o.min_penetration_mm, worst.penetration_mm);
      if (o.cone_judges) {
        const ConeContact c = r.printed.deepest_in_cone(tip, o.cone, floor);
        if (c.hit) {
          worst.penetration_mm = c.penetration_mm;
          worst.tip = tip;
          worst.contact = c.point;
          worst.contact_line = r.top_line[c.cell];
          worst.contact_surface = r.top_surface[c.cell];
          worst.part = "cone";
          const double dz = std::min(c.point.z() - tip.z(), o.cone.height_mm);
          worst.horizontal_mm = dz / tan_angle - (c.point - tip).head<2>().norm();
        }
      }
      if (head) {
        const HeadContact h =
            deepest_under_head(r.printed, *head, tip, o.cone, std::max(o.link_tolerance_mm, worst.penetration_mm));
        if (h.hit) {
          worst.penetration_mm = h.penetration_mm;
          worst.tip = tip;
          worst.contact = h.point;
          worst.contact_line = r.top_line[h.cell];
          worst.contact_surface = r.top_surface[h.cell];
          worst.part = head->parts()[static_cast<std::size_t>(h.part)];
          worst.horizontal_mm = (h.point - tip).head<2>().norm();
        }
      }
    }
    first = false;
    if (worst.penetration_mm > 0.0) {
      worst.line = m.line;
      worst.travel = !m.extrusion;
      worst.move_surface = m.surface;
      worst.move_depth_mm = m.depth_mm;
      if (m.role >= 0) worst.role = moves.roles[static_cast<std::size_t>(m.role)];
      r.collisions.push_back(worst);
    }
    if (m.extrusion) deposit(r, m, o.kept_margin_mm);
  }
  return r;
}

}  // namespace nps::check
