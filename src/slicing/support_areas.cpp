// Support areas: overhangs carried down layer by layer, cut back by the part and its gaps.
#include "nonplanar_slicer/slicing/support_areas.hpp"

#include <tbb/parallel_for.h>

#include "nonplanar_slicer/geometry/polygon_ops.hpp"

namespace nps {
namespace {

constexpr double kEpsilonMm = 1e-6;

// Pieces too small for a line are dropped: they would only leave specks of support.
ExPolygons without_specks(const ExPolygons& areas, double width_mm) {
  ExPolygons kept;
  for (const ExPolygon& piece : areas) {
    if (area_mm2(piece) >= width_mm * width_mm) kept.push_back(piece);
  }
  return kept;
}

// Where the support of layer 'i' may not go: the part on that layer and within the z gap below
// it, grown by the xy gap plus half a line (line centres go inside the support), and the part
// within the z gap above it, grown by half a line (no bead of it under the part there).
ExPolygons keep_out_of(const std::vector<Layer>& layers, const std::vector<ExPolygons>& slices,
                       const std::vector<ExPolygons>& gap_slices, std::size_t i, const SupportAreaOptions& o) {
  ExPolygons part = slices[i];
  const double lowest = layers[i].bottom_z_mm - o.z_distance_mm + kEpsilonMm;
  for (std::size_t k = i; k-- > 0 && layers[k].top_z_mm > lowest;) part.insert(part.end(), slices[k].begin(), slices[k].end());
  if (i < gap_slices.size()) part.insert(part.end(), gap_slices[i].begin(), gap_slices[i].end());
  ExPolygons above;
  const double highest = layers[i].top_z_mm + o.z_distance_mm - kEpsilonMm;
  for (std::size_t k = i + 1; k < slices.size() && k < layers.size() && layers[k].bottom_z_mm < highest; ++k)
    above.insert(above.end(), slices[k].begin(), slices[k].end());
  ExPolygons out = offset_ex(union_ex(part), scaled(o.xy_distance_mm + 0.5 * o.extrusion_width_mm));
  if (!above.empty()) out = union_ex(out, offset_ex(union_ex(above), scaled(0.5 * o.extrusion_width_mm)));
  return out;
}

}  // namespace

double support_gap_slice_z(const Layer& layer, double z_distance_mm) { return layer.bottom_z_mm - z_distance_mm; }

std::vector<LayerSupport> plan_support_areas(const std::vector<Layer>& layers, const std::vector<ExPolygons>& slices,
                                             const std::vector<ExPolygons>& gap_slices,
                                             const std::vector<LayerOverhangs>& overhangs,
                                             const SupportAreaOptions& o) {
  const std::size_t n = std::min(layers.size(), slices.size());
  std::vector<LayerSupport> result(n);
  // Each overhang lands on the highest layer whose top leaves the z gap under it.
  std::vector<ExPolygons> incoming(n);
  bool any = false;
  for (std::size_t j = 1; j < n && j < overhangs.size(); ++j) {
    if (overhangs[j].underside.empty()) continue;
    const double highest_top = layers[j].bottom_z_mm - o.z_distance_mm + kEpsilonMm;
    std::size_t i = j;
    while (i-- > 0 && layers[i].top_z_mm > highest_top) {}
    if (i >= n) continue;  // no layer fits under it: it lies too close to the bed
    incoming[i].insert(incoming[i].end(), overhangs[j].underside.begin(), overhangs[j].underside.end());
    any = true;
  }
  if (!any) return result;
  std::vector<ExPolygons> blocked(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) { blocked[i] = keep_out_of(layers, slices, gap_slices, i, o); });

  // Top down: what arrives joins the columns, which stop where they meet the part (they stand
  // on it); each layer prints them kept out of the part by the gaps.
  std::vector<ExPolygons> support(n);
  ExPolygons carry;
  for (std::size_t i = n; i-- > 0;) {
    if (!incoming[i].empty()) carry = union_ex(carry, union_ex(incoming[i]));
    if (carry.empty()) continue;
    carry = diff_ex(carry, slices[i]);
    support[i] = without_specks(diff_ex(carry, blocked[i]), o.extrusion_width_mm);
  }
  // Bottom up: on the bed alone a column stays only where the layer under it has support.
  if (o.buildplate_only) {
    for (std::size_t i = 1; i < n; ++i) {
      if (!support[i].empty()) support[i] = without_specks(intersection_ex(support[i], support[i - 1]), o.extrusion_width_mm);
    }
  }
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    if (support[i].empty()) return;
    ExPolygons contact;
    for (std::size_t k = i; k < n && k < i + static_cast<std::size_t>(o.interface_layers); ++k)
      contact.insert(contact.end(), incoming[k].begin(), incoming[k].end());
    if (!contact.empty()) result[i].interface = intersection_ex(support[i], union_ex(contact));
    result[i].body = result[i].interface.empty() ? support[i] : diff_ex(support[i], result[i].interface);
  });
  return result;
}

}  // namespace nps
