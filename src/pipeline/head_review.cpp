// Turning URDF head collisions into cuts of the nonplanar surfaces.
#include "nonplanar_slicer/pipeline/head_review.hpp"

#include <cstdio>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {

HeadCheckOptions head_check_options(const PrintConfig& config) {
  HeadCheckOptions options;
  options.voxel_mm = config.collision_voxel_mm;
  options.sample_spacing_mm = config.collision_sample_spacing_mm;
  // The tip's flat face is about twice the orifice. Voxels round material up by as much as
  // their size, so the zone is one voxel larger each way: the bead just printed beside the
  // tip must not count as a hit because its voxel sticks out.
  options.tip_clearance_height_mm = config.collision_tip_clearance_mm + config.collision_voxel_mm;
  options.tip_clearance_radius_mm = config.nozzle_diameter_mm * 2.0 + config.collision_voxel_mm;
  return options;
}

std::string describe(const HeadCollision& c) {
  char text[256];
  std::snprintf(text, sizeof text, "link '%s' hits printed material at (%.2f, %.2f, %.2f) in layer %d%s",
                c.link.c_str(), c.contact_mm.x(), c.contact_mm.y(), c.contact_mm.z(), c.layer + 1,
                c.during_travel ? " while travelling" : "");
  return text;
}

void add_head_cuts(const std::vector<HeadCollision>& collisions, double radius_mm,
                   std::map<int, HeadCut>& cuts) {
  std::map<int, Polygons> discs;
  for (const HeadCollision& c : collisions) {
    if (c.surface_id < 0) continue;
    HeadCut& cut = cuts[c.surface_id];
    if (cut.reason.empty()) cut.reason = describe(c);
    const std::vector<Vec3>& tips = c.all_tips_mm.empty() ? std::vector<Vec3>{c.tip_mm} : c.all_tips_mm;
    for (const Vec3& tip : tips) {
      // A 16-gon is round enough for a cut that is itself a safety margin.
      Polygon disc;
      for (int k = 0; k < 16; ++k) {
        const double a = 2.0 * M_PI * k / 16.0;
        disc.push_back(scaled_point(tip.x() + radius_mm * std::cos(a), tip.y() + radius_mm * std::sin(a)));
      }
      discs[c.surface_id].push_back(std::move(disc));
    }
  }
  for (auto& [id, polygons] : discs) cuts[id].area = union_ex(cuts[id].area, union_ex(polygons));
}

void apply_head_cuts(const std::map<int, HeadCut>& cuts, double min_area_mm2,
                     std::vector<NonplanarSurface>& surfaces) {
  for (NonplanarSurface& s : surfaces) {
    const auto cut = cuts.find(s.id);
    if (cut == cuts.end() || s.verdict == SurfaceVerdict::Rejected) continue;
    s.projection = diff_ex(s.projection, cut->second.area);
    s.kept_area_mm2 = area_mm2(s.projection);
    char text[400];
    if (s.kept_area_mm2 >= min_area_mm2) {
      s.verdict = SurfaceVerdict::Clipped;
      std::snprintf(text, sizeof text, "printhead: %s: clipped to %.1f of %.1f mm2", cut->second.reason.c_str(),
                    s.kept_area_mm2, s.area_mm2);
    } else {
      s.verdict = SurfaceVerdict::Rejected;
      std::snprintf(text, sizeof text, "printhead: %s: %.1f mm2 left, below nonplanar_min_area_mm2 %.1f",
                    cut->second.reason.c_str(), s.kept_area_mm2, min_area_mm2);
      s.projection.clear();
      s.kept_area_mm2 = 0.0;
    }
    s.reason = s.reason.empty() ? text : s.reason + "; " + text;
  }
}

}  // namespace nps
