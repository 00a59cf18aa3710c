// The deepest material under the URDF head's underside for one tip position, found by branch and bound over the height field's max pyramid.
#pragma once

#include <cstddef>

#include "checker/check_options.hpp"
#include "checker/head_underside.hpp"
#include "checker/height_field.hpp"

namespace nps::check {

struct HeadContact {
  bool hit = false;
  double penetration_mm = 0.0;  // material top above the underside there
  Vec3 point = Vec3::Zero();    // the material cell's centre at its top
  std::size_t cell = 0;
  int part = -1;  // index into HeadUnderside::parts()
};

// The material cell of 'field' whose top rises highest above tip.z + the underside at its
// offset from 'tip' (only contacts deeper than 'min_penetration_mm'). Material in the tip zone
// of 'cone' (no higher than tip_clearance_mm above the tip within tip_radius_mm of it) is the
// bead being laid and does not count.
HeadContact deepest_under_head(const HeightField& field, const HeadUnderside& head, const Vec3& tip, const Cone& cone,
                               double min_penetration_mm);

}  // namespace nps::check
