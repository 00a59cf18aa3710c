// Top error, kept area and brute-force reachability, measured on the replay's height field and the mesh's columns.
#include "checker/part_judgement.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "checker/mesh_top_probe.hpp"

namespace nps::check {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void add_error(TopError& e, double error, double& sum) {
  sum += error;
  e.max_mm = std::max(e.max_mm, error);
  ++e.cells;
}

}  // namespace

std::vector<std::pair<std::size_t, double>> surface_points(const TriangleMesh& mesh, const CandidateSurface& surface,
                                                           const GridFrame& frame, int stride) {
  std::map<std::size_t, double> highest;
  for (std::size_t f : surface.facets) {
    const Vec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
    const double full = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (std::abs(full) < 1e-14) continue;
    int ix0, iy0, ix1, iy1;
    frame.cell_range(a.head<2>().cwiseMin(b.head<2>()).cwiseMin(c.head<2>()),
                     a.head<2>().cwiseMax(b.head<2>()).cwiseMax(c.head<2>()), ix0, iy0, ix1, iy1);
    ix0 += (stride - ix0 % stride) % stride;
    iy0 += (stride - iy0 % stride) % stride;
    const auto edge = [](const Vec3& o, const Vec3& u, const Vec2& p) {
      return (u.x() - o.x()) * (p.y() - o.y()) - (u.y() - o.y()) * (p.x() - o.x());
    };
    for (int iy = iy0; iy <= iy1; iy += stride)
      for (int ix = ix0; ix <= ix1; ix += stride) {
        const Vec2 p = frame.centre(ix, iy) + Vec2(1.37e-7, 2.71e-7);
        const double l0 = edge(b, c, p) / full, l1 = edge(c, a, p) / full, l2 = edge(a, b, p) / full;
        if (l0 < 0.0 || l1 < 0.0 || l2 < 0.0) continue;
        const double z = l0 * a.z() + l1 * b.z() + l2 * c.z();
        auto [it, inserted] = highest.emplace(frame.index(ix, iy), z);
        if (!inserted) it->second = std::max(it->second, z);
      }
  }
  return {highest.begin(), highest.end()};
}

std::vector<bool> reachable_points(const MeshColumns& columns,
                                   const std::vector<std::pair<std::size_t, double>>& points, int home,
                                   const CheckOptions& o) {
  const GridFrame& frame = columns.frame();
  std::vector<float> material(frame.cell_count());
  tbb::parallel_for(std::size_t(0), frame.cell_count(),
                    [&](std::size_t c) { material[c] = columns.planar_top(c, o.layers, home); });
  HeightField field(frame);
  field.assign(material);
  std::vector<char> clear(points.size());
  tbb::parallel_for(std::size_t(0), points.size(), [&](std::size_t i) {
    const Vec2 xy = frame.centre(points[i].first);
    clear[i] = !field.deepest_in_cone(Vec3(xy.x(), xy.y(), points[i].second), o.cone, o.min_penetration_mm).hit;
  });
  return {clear.begin(), clear.end()};
}

Judgement judge(const TriangleMesh& mesh, const std::string& gcode, const CheckOptions& o, bool with_reachability) {
  Judgement j;
  const auto start = std::chrono::steady_clock::now();
  const MoveList moves = read_moves(gcode, o.default_width_mm);
  const BoundingBox3 bounds = mesh.bounds();
  const GridFrame frame = frame_for(moves, bounds.min.head<2>(), bounds.max.head<2>(), o.cell_mm);
  const Replay replay = replay_moves(moves, o, frame);
  j.collisions = replay.collisions;
  j.samples = replay.samples;
  j.replay_s = seconds_since(start);

  const auto reach_start = std::chrono::steady_clock::now();
  const MeshColumns columns(mesh, frame);
  const MeshTopProbe probe(mesh);
  double path_sum = 0.0;
  for (const Move& m : moves.moves) {
    if (!m.extrusion || m.surface < 0 || m.depth_mm > 1e-9) continue;
    const int steps = std::max(1, static_cast<int>(std::ceil((m.to - m.from).head<2>().norm() / o.sample_step_mm)));
    for (int k = 0; k <= steps; ++k) {
      const Vec3 p = m.from + (m.to - m.from) * (static_cast<double>(k) / steps);
      const double model = probe.top(p.head<2>());
      if (std::isnan(model)) continue;
      // A shell running inside another one (a post standing in the surface) is no top: solid
      // 1 mm above the nozzle says so. The collisions judge whether it could be printed there.
      const Vec2 at = (p.head<2>() - frame.origin) / frame.cell_mm;
      if (model > p.z() + 1.0 && at.x() >= 0 && at.y() >= 0 && at.x() < frame.nx && at.y() < frame.ny &&
          columns.inside(frame.index(static_cast<int>(at.x()), static_cast<int>(at.y())), p.z() + 1.0)) {
        ++j.path_buried_samples;
        continue;
      }
      add_error(j.path_top, std::abs(p.z() - model), path_sum);
    }
  }
  j.path_top.mean_mm = j.path_top.cells ? path_sum / static_cast<double>(j.path_top.cells) : 0.0;
  j.frame = frame;
  j.cell_marks.assign(frame.cell_count(), 0);
  for (std::size_t c = 0; c < frame.cell_count(); ++c)
    j.cell_marks[c] = static_cast<std::uint8_t>((std::isnan(columns.top(c)) ? 0 : kModel) |
                                                (replay.kept_surface[c] >= 0 ? kKept : 0));
  for (const Collision& c : j.collisions) {
    const Vec2 at = (c.tip.head<2>() - frame.origin) / frame.cell_mm;
    if (at.x() >= 0 && at.y() >= 0 && at.x() < frame.nx && at.y() < frame.ny)
      j.cell_marks[frame.index(static_cast<int>(at.x()), static_cast<int>(at.y()))] |= kCollisionTip;
  }
  const double min_nz = std::cos(o.surfaces.max_angle_deg * M_PI / 180.0);
  double kept_sum = 0.0, upward_sum = 0.0, upward_path_sum = 0.0;
  std::map<int, std::size_t> by_gcode;
  for (std::size_t c = 0; c < frame.cell_count(); ++c) {
    if (replay.kept_surface[c] >= 0) ++by_gcode[replay.kept_surface[c]];
    const double model = columns.top(c);
    if (std::isnan(model) || replay.printed.is_empty(c)) continue;
    const double error = std::abs(static_cast<double>(replay.printed.at(c)) - model);
    if (replay.visible_surface[c] >= 0) add_error(j.kept_top, error, kept_sum);
    if (columns.top_normal_z(c) >= min_nz) add_error(j.upward_top, error, upward_sum);
  }
  // Every sample of every extrusion that stays visible (nothing ends up more than a quarter layer
  // above it) over an upward facet: the nozzle's Z against the model's top there.
  for (const Move& m : moves.moves) {
    if (!m.extrusion) continue;
    const int steps = std::max(1, static_cast<int>(std::ceil((m.to - m.from).head<2>().norm() / o.sample_step_mm)));
    for (int k = 0; k <= steps; ++k) {
      const Vec3 p = m.from + (m.to - m.from) * (static_cast<double>(k) / steps);
      const Vec2 at = (p.head<2>() - frame.origin) / frame.cell_mm;
      if (at.x() < 0 || at.y() < 0 || at.x() >= frame.nx || at.y() >= frame.ny) continue;
      const std::size_t c = frame.index(static_cast<int>(at.x()), static_cast<int>(at.y()));
      if (replay.printed.is_empty(c) || replay.printed.at(c) > p.z() + 0.25 * o.layers.layer_height_mm) continue;
      if (std::isnan(columns.top(c)) || columns.top_normal_z(c) < min_nz) continue;
      const double model = probe.top(p.head<2>());
      if (!std::isnan(model)) add_error(j.upward_path_top, std::abs(p.z() - model), upward_path_sum);
    }
  }
  j.kept_top.mean_mm = j.kept_top.cells ? kept_sum / static_cast<double>(j.kept_top.cells) : 0.0;
  j.upward_top.mean_mm = j.upward_top.cells ? upward_sum / static_cast<double>(j.upward_top.cells) : 0.0;
  j.upward_path_top.mean_mm =
      j.upward_path_top.cells ? upward_path_sum / static_cast<double>(j.upward_path_top.cells) : 0.0;
  for (const auto& [id, cells] : by_gcode) {
    j.kept_by_gcode_surface.emplace_back(id, static_cast<double>(cells) * frame.cell_area_mm2());
    j.kept_mm2 += static_cast<double>(cells) * frame.cell_area_mm2();
  }

  const int stride = std::max(1, static_cast<int>(std::floor(o.reach_grid_mm / o.cell_mm + 1e-9)));
  const double point_area = frame.cell_area_mm2() * stride * stride;
  for (CandidateSurface& s : find_candidate_surfaces(mesh, o.surfaces)) {
    if (!s.candidate) continue;
    SurfaceResult r;
    r.home_layer = o.layers.highest_layer_at_or_below(s.z_max);
    // Points inside other material (a post or wall standing in the surface) are no top at all.
    auto points = surface_points(mesh, s, frame, stride);
    points.erase(std::remove_if(points.begin(), points.end(),
                                [&](const auto& p) { return columns.inside(p.first, p.second + 0.01); }),
                 points.end());
    r.points_mm2 = static_cast<double>(points.size()) * point_area;
    std::vector<bool> clear;
    if (with_reachability) clear = reachable_points(columns, points, r.home_layer, o);
    std::map<int, std::size_t> over;
    std::size_t kept = 0, reachable = 0, kept_unreachable = 0, kept_reachable = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      j.cell_marks[points[i].first] |=
          static_cast<std::uint8_t>(kCandidate | (with_reachability && clear[i] ? kReachable : 0));
      const int id = replay.kept_surface[points[i].first];
      const bool is_clear = with_reachability && clear[i];
      reachable += is_clear;
      if (id < 0) continue;
      ++over[id];
      ++kept;
      if (with_reachability && !is_clear) ++kept_unreachable;
      if (is_clear) ++kept_reachable;
    }
    r.kept_mm2 = static_cast<double>(kept) * point_area;
    r.reachable_mm2 = with_reachability ? static_cast<double>(reachable) * point_area : -1.0;
    r.kept_unreachable_mm2 = static_cast<double>(kept_unreachable) * point_area;
    r.kept_reachable_mm2 = static_cast<double>(kept_reachable) * point_area;
    j.kept_reachable_mm2 += r.kept_reachable_mm2;
    j.kept_unreachable_mm2 += r.kept_unreachable_mm2;
    for (const auto& [id, n] : over) r.gcode_surfaces.emplace_back(id, static_cast<double>(n) * point_area);
    j.kept_on_candidates_mm2 += r.kept_mm2;
    if (with_reachability) j.reachable_mm2 += r.reachable_mm2;
    r.surface = std::move(s);
    j.surfaces.push_back(std::move(r));
  }
  j.reachability_s = seconds_since(reach_start);
  return j;
}

std::string Judgement::summary(std::size_t max_collisions) const {
  std::ostringstream out;
  out.precision(4);
  out << collisions.size() << " collisions in " << samples << " samples; kept " << kept_reachable_mm2
      << " of reachable " << reachable_mm2 << " mm2 (and " << kept_unreachable_mm2 << " mm2 unreachable) on "
      << surfaces.size() << " candidates; top shell paths off the model top by mean " << path_top.mean_mm << " max "
      << path_top.max_mm << " mm (" << path_top.cells << " samples, " << path_buried_samples
      << " more inside other shells); height field on kept area mean "
      << kept_top.mean_mm << " max " << kept_top.max_mm << " mm (" << kept_top.cells << " cells), on upward area mean "
      << upward_top.mean_mm << " max " << upward_top.max_mm << " mm (nozzle path there mean " << upward_path_top.mean_mm
      << " max " << upward_path_top.max_mm << " mm); replay " << replay_s << " s, reachability "
      << reachability_s << " s\n";
  for (std::size_t i = 0; i < std::min(max_collisions, collisions.size()); ++i)
    out << "  collision: " << collisions[i].describe() << "\n";
  for (const SurfaceResult& s : surfaces) {
    out << "  surface: " << s.surface.area_mm2 << " mm2, z " << s.surface.z_min << ".." << s.surface.z_max << ", slope "
        << s.surface.max_slope_deg << " deg, home layer " << s.home_layer << ": reachable " << s.reachable_mm2
        << ", kept " << s.kept_reachable_mm2 << " of it and " << s.kept_unreachable_mm2
        << " unreachable mm2; G-code surfaces";
    for (const auto& [id, area] : s.gcode_surfaces) out << " " << id << ":" << area;
    out << "\n";
  }
  return out.str();
}

}  // namespace nps::check
