// Support lines: rectilinear or grid body, dense interface across it, a dense first layer.
#include "nonplanar_slicer/toolpaths/support_toolpaths.hpp"

#include <algorithm>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/toolpaths/infill.hpp"
#include "nonplanar_slicer/toolpaths/layer_toolpaths.hpp"

namespace nps {
namespace {

void add_lines(const ExPolygons& area, ExtrusionRole role, const FillOptions& fill, double width_mm,
               std::vector<PlanarPath>& out) {
  if (area.empty()) return;
  FillPaths paths = fill_area(area, fill);
  for (Polyline& line : paths.lines) out.push_back({role, std::move(line), false, width_mm});
  for (Polygon& loop : paths.loops) out.push_back({role, std::move(loop), true, width_mm});
}

}  // namespace

SupportPathOptions support_path_options(const PrintConfig& config) {
  SupportPathOptions o;
  o.pattern = config.support_pattern;
  o.spacing_mm = config.support_spacing_mm;
  o.interface_spacing_mm = config.support_interface_spacing_mm;
  o.extrusion_width_mm = config.extrusion_width_mm;
  return o;
}

std::vector<PlanarPath> plan_support_paths(const LayerSupport& support, int layer_index, double height_mm,
                                           const SupportPathOptions& o) {
  std::vector<PlanarPath> paths;
  const double spacing_mm = line_spacing_mm(o.extrusion_width_mm, height_mm);
  FillOptions body;
  body.pattern = o.pattern == SupportPattern::Grid ? InfillPattern::Grid : InfillPattern::Rectilinear;
  body.angle_deg = o.angle_deg;
  body.spacing = scaled(spacing_mm);
  const double body_spacing_mm = layer_index == 0 ? std::min(o.spacing_mm, o.interface_spacing_mm) : o.spacing_mm;
  body.density = std::min(1.0, spacing_mm / std::max(spacing_mm, body_spacing_mm));
  FillOptions interface = body;
  interface.pattern = InfillPattern::Rectilinear;
  interface.angle_deg = o.angle_deg + 90.0;
  interface.density = std::min(1.0, spacing_mm / std::max(spacing_mm, o.interface_spacing_mm));
  add_lines(support.body, ExtrusionRole::SupportMaterial, body, o.extrusion_width_mm, paths);
  // The interface is outlined first: the lines inside end on the grid, up to a spacing short of
  // the edge, and the part's walls above the edge of the support need it there.
  for (const ExPolygon& piece : support.interface) {
    paths.push_back({ExtrusionRole::SupportInterface, piece.contour, true, o.extrusion_width_mm});
    for (const Polygon& hole : piece.holes) paths.push_back({ExtrusionRole::SupportInterface, hole, true, o.extrusion_width_mm});
  }
  add_lines(offset_ex(support.interface, -scaled(spacing_mm)), ExtrusionRole::SupportInterface, interface,
            o.extrusion_width_mm, paths);
  return paths;
}

}  // namespace nps
