// Builds the indexed TriangleMesh from a facet soup: vertex merging, degenerate and duplicate removal, normals.
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "nonplanar_slicer/common/error.hpp"

namespace nps {
namespace {

// Exact float bits of a coordinate, with -0 folded onto +0 so they merge.
std::uint32_t coordinate_bits(float value) {
  if (value == 0.0f) value = 0.0f;
  std::uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

// Spreads three 32-bit words over all bits (the 64-bit finaliser of MurmurHash3): nearby float
// coordinates differ only in low mantissa bits, which a weak hash clusters into long probe runs.
std::uint32_t mix_hash(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  std::uint64_t h = (static_cast<std::uint64_t>(a) << 32 | b) ^ (static_cast<std::uint64_t>(c) * 0x9E3779B97F4A7C15ull);
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ull;
  h ^= h >> 33;
  return static_cast<std::uint32_t>(h);
}

std::size_t table_size_for(std::size_t entries) {
  std::size_t size = 16;
  while (size < 2 * entries) size <<= 1;
  return size;
}

// Open-addressing hash from exact coordinates to vertex index: a std::unordered_map is several
// times slower on the millions of corners of a big mesh. Keys sit in the slots so a lookup costs
// one cache miss, and a small table of recently seen corners catches most lookups first, since
// files list neighbouring facets near each other. The big table grows as vertices arrive: a
// closed mesh has about six times fewer vertices than corners.
class VertexMerger {
 public:
  explicit VertexMerger(std::size_t corner_count)
      : slots_(table_size_for(corner_count / 6 + 16)), recent_(kRecentSlots) {
    points_.reserve(corner_count / 6 + 16);
  }

  int index_of(const Vec3f& p) {
    const Key key{coordinate_bits(p.x()), coordinate_bits(p.y()), coordinate_bits(p.z())};
    const std::uint32_t h = mix_hash(key[0], key[1], key[2]);
    Slot& cached = recent_[h & (kRecentSlots - 1)];
    if (cached.index >= 0 && cached.key == key) return cached.index;
    const std::size_t mask = slots_.size() - 1;
    std::size_t slot = h & mask;
    while (slots_[slot].index >= 0) {
      if (slots_[slot].key == key) return (cached = slots_[slot]).index;
      slot = (slot + 1) & mask;
    }
    const int index = static_cast<int>(points_.size());
    slots_[slot] = Slot{key, index};
    cached = slots_[slot];
    points_.push_back(p);
    if (2 * points_.size() > slots_.size()) grow();
    return index;
  }

  const std::vector<Vec3f>& points() const { return points_; }

 private:
  using Key = std::array<std::uint32_t, 3>;
  struct Slot {
    Key key{};
    int index = -1;
  };
  static constexpr std::size_t kRecentSlots = 8192;

  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& entry : old) {
      if (entry.index < 0) continue;
      std::size_t slot = mix_hash(entry.key[0], entry.key[1], entry.key[2]) & mask;
      while (slots_[slot].index >= 0) slot = (slot + 1) & mask;
      slots_[slot] = entry;
    }
  }

  std::vector<Slot> slots_;
  std::vector<Slot> recent_;
  std::vector<Vec3f> points_;
};

bool is_finite(const std::array<Vec3f, 3>& facet) {
  for (const Vec3f& p : facet)
    if (!p.allFinite()) return false;
  return true;
}

// A facet is degenerate when two corners coincide or its area vanishes next to its edge length;
// otherwise 'normal' receives its winding's unit normal.
bool is_degenerate(const std::array<Vec3f, 3>& facet, Vec3& normal) {
  if (facet[0] == facet[1] || facet[1] == facet[2] || facet[2] == facet[0]) return true;
  const Vec3 a = facet[0].cast<double>(), b = facet[1].cast<double>(), c = facet[2].cast<double>();
  const Vec3 cross = (b - a).cross(c - a);
  const double twice_area = cross.norm();
  const double longest_sq = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  if (twice_area <= 1e-12 * longest_sq) return true;
  normal = cross / twice_area;
  return false;
}

// A file normal needs recomputing when it is missing (zero), broken or points against the winding.
bool normal_disagrees(const Vec3f& given, const Vec3& winding) {
  return given == Vec3f::Zero() || !given.allFinite() || given.cast<double>().dot(winding) < 0.0;
}

// The facet's corners rotated so the smallest index comes first: identical facets then compare
// equal whatever corner the file started with.
std::array<int, 3> canonical_rotation(const std::array<int, 3>& f) {
  if (f[1] < f[0] && f[1] < f[2]) return {f[1], f[2], f[0]};
  if (f[2] < f[0] && f[2] < f[1]) return {f[2], f[0], f[1]};
  return f;
}

// Removes facets that repeat another one corner for corner; returns how many were removed.
std::size_t remove_duplicate_facets(std::vector<std::array<int, 3>>& facets) {
  std::vector<int> slots(table_size_for(facets.size()), -1);
  const std::size_t mask = slots.size() - 1;
  std::size_t kept = 0;
  for (std::size_t f = 0; f < facets.size(); ++f) {
    const std::array<int, 3> key = canonical_rotation(facets[f]);
    std::size_t slot = mix_hash(static_cast<std::uint32_t>(key[0]), static_cast<std::uint32_t>(key[1]),
                                static_cast<std::uint32_t>(key[2])) & mask;
    bool duplicate = false;
    while (slots[slot] >= 0) {
      if (canonical_rotation(facets[static_cast<std::size_t>(slots[slot])]) == key) {
        duplicate = true;
        break;
      }
      slot = (slot + 1) & mask;
    }
    if (duplicate) continue;
    facets[kept] = facets[f];
    slots[slot] = static_cast<int>(kept);
    ++kept;
  }
  const std::size_t removed = facets.size() - kept;
  facets.resize(kept);
  return removed;
}

Vec3 winding_normal(const TriangleMesh& mesh, std::size_t f) {
  const Vec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
  return (b - a).cross(c - a).normalized();
}

}  // namespace

BoundingBox3 TriangleMesh::bounds() const {
  BoundingBox3 box;
  for (const Vec3& v : vertices) box.extend(v);
  return box;
}

double TriangleMesh::volume() const {
  if (vertices.empty()) return 0.0;
  // Measured from a vertex of the mesh rather than the origin, so far-placed parts keep precision.
  const Vec3 origin = vertices.front();
  double six_volume = 0.0;
  for (std::size_t f = 0; f < facets.size(); ++f) {
    const Vec3 a = corner(f, 0) - origin, b = corner(f, 1) - origin, c = corner(f, 2) - origin;
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

void compute_facet_normals(TriangleMesh& mesh) {
  mesh.facet_normals.resize(mesh.facets.size());
  for (std::size_t f = 0; f < mesh.facets.size(); ++f) mesh.facet_normals[f] = winding_normal(mesh, f);
}

TriangleMesh build_mesh(const FacetSoup& soup, MeshReport* report) {
  MeshReport local_report;
  MeshReport& r = report ? *report : local_report;
  r = MeshReport{};
  r.input_facets = soup.facets.size();
  if (soup.facets.empty())
    throw InputError("mesh has no facets; a mesh needs at least one facet of non-zero area");

  TriangleMesh mesh;
  VertexMerger merger(soup.facets.size() * 3);
  mesh.facets.reserve(soup.facets.size());
  for (std::size_t f = 0; f < soup.facets.size(); ++f) {
    const std::array<Vec3f, 3>& facet = soup.facets[f];
    if (!is_finite(facet))
      throw InputError("mesh facet #" + std::to_string(f + 1) +
                       " has a NaN or infinite coordinate; only finite coordinates are allowed");
    Vec3 winding;
    if (is_degenerate(facet, winding)) {
      ++r.degenerate_facets_removed;
      continue;
    }
    if (normal_disagrees(f < soup.normals.size() ? soup.normals[f] : Vec3f::Zero(), winding)) ++r.normals_recomputed;
    mesh.facets.push_back({merger.index_of(facet[0]), merger.index_of(facet[1]), merger.index_of(facet[2])});
  }
  if (mesh.facets.empty())
    throw InputError("mesh has no usable facet (" + std::to_string(r.input_facets) +
                     " facets, all of zero area); a mesh needs at least one facet of non-zero area");
  mesh.vertices.reserve(merger.points().size());
  for (const Vec3f& p : merger.points()) mesh.vertices.push_back(p.cast<double>());
  r.vertices = mesh.vertices.size();
  if (r.degenerate_facets_removed > 0)
    r.repairs.push_back("removed " + std::to_string(r.degenerate_facets_removed) +
                        " degenerate facets (zero area or repeated corner)");
  if (r.normals_recomputed > 0)
    r.repairs.push_back("recomputed " + std::to_string(r.normals_recomputed) +
                        " facet normals that were zero or opposite to the winding");

  build_neighbours(mesh, &r);
  // Duplicate facets always leave non-manifold edges, so clean meshes skip looking for them.
  if (r.non_manifold_edges > 0) {
    const std::size_t duplicates = remove_duplicate_facets(mesh.facets);
    if (duplicates > 0) {
      r.repairs.push_back("removed " + std::to_string(duplicates) + " duplicate facets");
      build_neighbours(mesh, &r);
    }
  }
  repair_orientation(mesh, &r);
  compute_facet_normals(mesh);
  return mesh;
}

}  // namespace nps
