// Builds the seeded random parts and the hand-made reachability cases from height fields and boxes.
#include "support/generated_parts.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "support/mesh_models.hpp"

namespace nps::models {
namespace {

// Uniform numbers from the raw 32-bit output (std:: distributions differ between libraries).
class Dice {
 public:
  explicit Dice(std::uint32_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(engine_()) / 4294967296.0); }
  int count(int lo, int hi) { return std::min(hi, lo + static_cast<int>(uniform(0.0, hi - lo + 1))); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }

 private:
  std::mt19937 engine_;
};

// A smooth bump of 'height' and 'radius': height * (1 - (d/r)^2)^2, steepest at d = r/sqrt(3)
// with slope 1.54 height / radius.
struct Bump {
  double cx, cy, radius, height;
  double at(double x, double y) const {
    const double u2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (radius * radius);
    return u2 >= 1.0 ? 0.0 : height * (1.0 - u2) * (1.0 - u2);
  }
};

// z = k ((x-cx)^2 - (y-cy)^2) faded out by a bump window of 'radius'.
struct Saddle {
  double cx, cy, radius, k;
  double at(double x, double y) const {
    const double u2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (radius * radius);
    if (u2 >= 1.0) return 0.0;
    return k * ((x - cx) * (x - cx) - (y - cy) * (y - cy)) * (1.0 - u2) * (1.0 - u2);
  }
};

std::string fixed(double v) {
  std::ostringstream out;
  out.precision(3);
  out << v;
  return out.str();
}

}  // namespace

GeneratedPart make_generated_part(std::uint32_t seed) {
  Dice dice(seed * 2654435761u + 12345u);
  GeneratedPart part;
  part.seed = seed;
  part.name = "generated seed " + std::to_string(seed);
  const double sx = dice.uniform(30.0, 60.0), sy = dice.uniform(30.0, 60.0);
  const double base = dice.uniform(2.5, 5.0);
  std::ostringstream what;
  what << fixed(sx) << " x " << fixed(sy) << " mm block, base " << fixed(base) << " mm";

  std::vector<Bump> bumps;
  const int domes = dice.count(1, 3), valleys = dice.count(0, 2);
  for (int i = 0; i < domes + valleys; ++i) {
    const double radius = dice.uniform(6.0, 0.5 * std::min(sx, sy));
    const double slope_deg = dice.uniform(6.0, 28.0);  // steepest point; above 20 only its flanks leave the candidates
    double height = radius * std::tan(slope_deg * M_PI / 180.0) / 1.54;
    const bool valley = i >= domes;
    if (valley) height = -std::min(height, base - 1.0);
    height = std::min(height, 7.0);
    bumps.push_back({dice.uniform(0.0, sx), dice.uniform(0.0, sy), radius, height});
    what << (valley ? ", valley " : ", dome ") << "r " << fixed(radius) << " h " << fixed(height) << " at ("
         << fixed(bumps.back().cx) << ", " << fixed(bumps.back().cy) << ")";
  }
  double ramp_x = 0.0, ramp_y = 0.0;
  if (dice.chance(0.5)) {
    const double angle = dice.uniform(2.0, 8.0) * M_PI / 180.0, direction = dice.uniform(0.0, 2.0 * M_PI);
    ramp_x = std::tan(angle) * std::cos(direction);
    ramp_y = std::tan(angle) * std::sin(direction);
    what << ", ramp " << fixed(std::atan(std::hypot(ramp_x, ramp_y)) * 180.0 / M_PI) << " deg";
  }
  std::vector<Saddle> saddles;
  if (dice.chance(0.4)) {
    const double radius = dice.uniform(8.0, 0.5 * std::min(sx, sy) + 4.0);
    saddles.push_back(
        {dice.uniform(0.3 * sx, 0.7 * sx), dice.uniform(0.3 * sy, 0.7 * sy), radius, dice.uniform(0.004, 0.012)});
    what << ", saddle r " << fixed(radius);
  }
  // The ramp rises from the lowest corner, so the field stays above the bed.
  const double ramp_low = std::min({0.0, ramp_x * sx, ramp_y * sy, ramp_x * sx + ramp_y * sy});
  const auto height = [&](double x, double y) {
    double z = base + ramp_x * x + ramp_y * y - ramp_low;
    for (const Bump& b : bumps) z += b.at(x, y);
    for (const Saddle& s : saddles) z += s.at(x, y);
    return std::max(z, 0.8);
  };
  const int grid = static_cast<int>(std::ceil(std::max(sx, sy) / 0.6));
  std::vector<std::pair<TriangleMesh, Vec3>> shells;
  shells.emplace_back(make_heightfield_block(sx, sy, grid, height, part.name), Vec3::Zero());

  const int posts = dice.count(0, 2);
  for (int i = 0; i < posts; ++i) {
    const double side = dice.uniform(3.0, 8.0), tall = base + dice.uniform(3.0, 16.0);
    const Vec3 at(dice.uniform(0.0, sx - side), dice.uniform(0.0, sy - side), 0.0);
    shells.emplace_back(make_box(Vec3(side, side, tall)), at);
    what << ", post " << fixed(side) << " mm, " << fixed(tall) << " mm tall at (" << fixed(at.x()) << ", "
         << fixed(at.y()) << ")";
  }
  if (dice.chance(0.45)) {
    const double thick = dice.uniform(2.0, 4.0), tall = base + dice.uniform(4.0, 18.0);
    const double gap = dice.uniform(-1.0, 3.0);  // < 0: overlaps the block
    const int side = dice.count(0, 3);           // beside x = 0, x = sx, y = 0, y = sy
    const bool along_y = side < 2;
    const double length = dice.uniform(10.0, along_y ? sy : sx);
    const double start = dice.uniform(0.0, (along_y ? sy : sx) - length);
    Vec3 size = along_y ? Vec3(thick, length, tall) : Vec3(length, thick, tall);
    Vec3 at = Vec3::Zero();
    if (side == 0) at = Vec3(-thick - gap, start, 0.0);
    if (side == 1) at = Vec3(sx + gap, start, 0.0);
    if (side == 2) at = Vec3(start, -thick - gap, 0.0);
    if (side == 3) at = Vec3(start, sy + gap, 0.0);
    shells.emplace_back(make_box(size), at);
    what << ", wall " << fixed(tall) << " mm tall, " << fixed(length) << " mm long, gap " << fixed(gap) << " on side "
         << side;
  }
  // Shells must not stand at negative x or y (the models start at the origin; the slicer centres them).
  Vec2 low = Vec2::Zero();
  for (const auto& [mesh, at] : shells) low = low.cwiseMin(at.head<2>());
  for (auto& [mesh, at] : shells) at.head<2>() -= low;
  part.mesh = make_shells(shells, part.name);
  part.description = what.str();
  return part;
}

std::vector<GeneratedPart> make_generated_parts(int count, std::uint32_t first_seed) {
  std::vector<GeneratedPart> parts;
  for (int i = 0; i < count; ++i) parts.push_back(make_generated_part(first_seed + static_cast<std::uint32_t>(i)));
  return parts;
}

TriangleMesh make_overlapping_domes() {
  const auto cap = [](double x, double y, double cx, double cy, double footprint, double edge_slope_deg) {
    const double sphere = footprint / std::sin(edge_slope_deg * M_PI / 180.0);
    const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
    if (d2 >= footprint * footprint) return 0.0;
    return std::sqrt(sphere * sphere - d2) - std::sqrt(sphere * sphere - footprint * footprint);
  };
  const auto height = [&](double x, double y) {
    return 3.0 + std::max(cap(x, y, 22.0, 22.0, 15.0, 18.0), cap(x, y, 46.0, 22.0, 17.0, 31.5));
  };
  return make_heightfield_block(68.0, 44.0, 136, height, "overlapping domes");
}

TriangleMesh make_ramp_with_post() {
  return make_shells(
      {{make_ramp(6.0, 50.0, 36.0, 2.0), Vec3::Zero()}, {make_box(Vec3(6.0, 6.0, 14.0)), Vec3(22.0, 15.0, 0.0)}},
      "ramp with post");
}

TriangleMesh make_ramp_beside_wall(bool wall_at_high_end) {
  const TriangleMesh ramp = make_ramp(5.0, 40.0, 30.0, 2.0), wall = make_box(Vec3(4.0, 30.0, 20.0));
  if (wall_at_high_end)
    return make_shells({{ramp, Vec3::Zero()}, {wall, Vec3(39.0, 0.0, 0.0)}}, "ramp with a wall at its high end");
  return make_shells({{wall, Vec3::Zero()}, {ramp, Vec3(3.0, 0.0, 0.0)}}, "ramp with a wall at its low end");
}

std::vector<GeneratedPart> make_hand_made_cases() {
  std::vector<GeneratedPart> cases;
  const auto add = [&](const std::string& name, const std::string& description, TriangleMesh mesh) {
    GeneratedPart p;
    p.name = name;
    p.description = description;
    p.mesh = std::move(mesh);
    cases.push_back(std::move(p));
  };
  add("overlapping domes",
      "68 x 44 mm plate, domes 18 deg (r 15) and 31.5 deg (r 17) steep at their edges, 24 mm apart: the valley rises "
      "at 26 deg",
      make_overlapping_domes());
  add("ramp with post", "6 deg ramp 50 x 36 mm, 6 x 6 x 14 mm post in its middle", make_ramp_with_post());
  add("ramp, wall at low end", "5 deg ramp 40 x 30 mm, 20 mm wall at its low end", make_ramp_beside_wall(false));
  add("ramp, wall at high end", "5 deg ramp 40 x 30 mm, 20 mm wall at its high end", make_ramp_beside_wall(true));
  add("sin-cos waves", "40 mm, amplitude 4, base 10, wavelength 40 (nps_make_models)",
      make_sincos_waves(40.0, 4.0, 10.0, 40.0, 80));
  return cases;
}

}  // namespace nps::models
