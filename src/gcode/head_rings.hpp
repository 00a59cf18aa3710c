// The printhead around the nozzle as rings of doubling radius, for the travels to rise over (private to gcode/).
#pragma once

#include <vector>

#include "nonplanar_slicer/geometry/head_underside.hpp"

namespace nps {

// A ring of the head around the nozzle: within 'radius_mm' of the tip (and beyond the ring
// before), no part of the head is lower than 'lowest_mm' above the tip.
struct HeadRing {
  double radius_mm;
  double lowest_mm;
};

// The head's rings of doubling radius from 1 mm, each one cell wider on both sides (material
// and head are known to a cell); none without a head.
std::vector<HeadRing> head_rings(const HeadUnderside* head);

}  // namespace nps
