// Ironing paths: a fine rectilinear fill of the top area, and the flow that makes it little.
#include "nonplanar_slicer/toolpaths/ironing.hpp"

#include "nonplanar_slicer/geometry/polygon_ops.hpp"
#include "nonplanar_slicer/toolpaths/infill.hpp"
#include "nonplanar_slicer/toolpaths/layer_toolpaths.hpp"

namespace nps {

std::vector<PlanarPath> plan_ironing(const ExPolygons& top_area, double spacing_mm, double angle_deg, double width_mm) {
  std::vector<PlanarPath> paths;
  if (top_area.empty()) return paths;
  const ExPolygons area = offset_ex(top_area, -scaled(0.25 * width_mm));
  FillOptions fill;
  fill.pattern = InfillPattern::Rectilinear;
  fill.density = 1.0;
  fill.angle_deg = angle_deg;
  fill.spacing = scaled(spacing_mm);
  FillPaths lines = fill_area(area, fill);
  for (Polyline& line : lines.lines) paths.push_back({ExtrusionRole::Ironing, std::move(line), false, width_mm});
  return paths;
}

double ironing_flow_factor(double flow, double spacing_mm, double width_mm, double height_mm) {
  const double normal_spacing = line_spacing_mm(width_mm, height_mm);
  return normal_spacing > 0.0 ? flow * spacing_mm / normal_spacing : 0.0;
}

std::vector<ExPolygons> areas_open_above(const std::vector<ExPolygons>& slices) {
  std::vector<ExPolygons> open(slices.size());
  ExPolygons above;
  for (std::size_t i = slices.size(); i-- > 0;) {
    open[i] = above.empty() ? slices[i] : diff_ex(slices[i], above);
    above = union_ex(above, slices[i]);
  }
  return open;
}

}  // namespace nps
