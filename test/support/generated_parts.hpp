// Seeded random parts (smooth height fields with domes, ramps, valleys, saddles, posts and walls) and the hand-made reachability cases.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps::models {

struct GeneratedPart {
  std::string name;         // "generated seed 7", "overlapping domes", ...
  std::uint32_t seed = 0;   // 0 for the hand-made cases
  std::string description;  // what was put on it (positions in the block's own coordinates), for failure messages
  TriangleMesh mesh;
};

// The part of 'seed': a 30-60 mm block whose top is a smooth random height field (domes,
// valleys, an overall ramp, saddles), with random posts and walls (closed boxes overlapping
// or beside the block). The same seed gives the same mesh on every platform (own uniform
// numbers from std::mt19937's raw output).
GeneratedPart make_generated_part(std::uint32_t seed);

// make_generated_part for seeds first_seed .. first_seed + count - 1.
std::vector<GeneratedPart> make_generated_parts(int count, std::uint32_t first_seed = 1);

// Two overlapping shallow domes on a 3 mm plate: the lower one (2.4 mm high) at most 18 degrees
// steep, the higher one (4.7 mm) rising from the valley between them at about 26 degrees.
TriangleMesh make_overlapping_domes();

// A 6 degree ramp 50 x 36 mm with a 6 x 6 x 14 mm post in its middle.
TriangleMesh make_ramp_with_post();

// A 5 degree ramp 40 x 30 mm beside a 20 mm tall, 4 mm thick wall across its full width,
// overlapping it by 1 mm at its low end or (wall_at_high_end) at its high end.
TriangleMesh make_ramp_beside_wall(bool wall_at_high_end);

// The hand-made cases above, named, plus the thesis's sin-cos waves (nps_make_models' size).
std::vector<GeneratedPart> make_hand_made_cases();

}  // namespace nps::models
