// libFuzzer target: build_mesh (vertex merging, degenerate and duplicate facets, neighbours,
// orientation repair) on triangle soup decoded from the bytes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz/fuzz_check.hpp"
#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace {

// Reads coordinates from the bytes. Most come from a 16-step grid, so corners coincide and the
// soup has shared edges, duplicates, slivers, flips and non-manifold fans; a byte of 0xF0 or
// more takes the next four bytes as a raw float instead (NaN, infinities, huge and tiny values).
class SoupDecoder {
 public:
  SoupDecoder(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  // A facet needs nine bytes at least; a raw float cut short by the end reads as 0.
  bool has_facet() const { return pos_ + 9 <= size_; }

  float next_coordinate() {
    if (pos_ >= size_) return 0.0f;
    const std::uint8_t b = data_[pos_++];
    if (b < 0xF0 || pos_ + 4 > size_) return static_cast<float>(b & 0x0F) * 0.5f + static_cast<float>(b >> 4) * 1e-6f;
    float value = 0.0f;
    std::memcpy(&value, data_ + pos_, 4);
    pos_ += 4;
    return value;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

bool neighbours_agree(const nps::TriangleMesh& mesh) {
  for (std::size_t f = 0; f < mesh.facet_count(); ++f) {
    for (int e = 0; e < 3; ++e) {
      const int g = mesh.neighbours[f][static_cast<std::size_t>(e)];
      if (g < 0) continue;
      if (static_cast<std::size_t>(g) >= mesh.facet_count()) return false;
      bool back = false;
      for (int k = 0; k < 3; ++k) back = back || mesh.neighbours[static_cast<std::size_t>(g)][static_cast<std::size_t>(k)] == static_cast<int>(f);
      if (!back) return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  SoupDecoder decoder(data, size);
  nps::FacetSoup soup;
  while (decoder.has_facet() && soup.facets.size() < 4000) {
    std::array<nps::Vec3f, 3> facet;
    for (nps::Vec3f& corner : facet)
      for (int k = 0; k < 3; ++k) corner[k] = decoder.next_coordinate();
    soup.facets.push_back(facet);
    // Some files give normals, some zero ones: half the facets get a (wrong) one.
    soup.normals.push_back(soup.facets.size() % 2 ? nps::Vec3f(0, 0, 1) : nps::Vec3f::Zero());
  }
  nps::MeshReport report;
  try {
    const nps::TriangleMesh mesh = nps::build_mesh(soup, &report);
    nps::fuzz::require(mesh.facet_count() > 0, "a built mesh has facets");
    nps::fuzz::require(mesh.facet_count() + report.degenerate_facets_removed <= soup.facets.size(),
                       "building never invents facets");
    nps::fuzz::require(mesh.facet_normals.size() == mesh.facet_count() && mesh.neighbours.size() == mesh.facet_count(),
                       "one normal and one neighbour triple per facet");
    nps::fuzz::require(report.vertices == mesh.vertices.size(), "the report counts the vertices");
    for (std::size_t f = 0; f < mesh.facet_count(); ++f) {
      for (int index : mesh.facets[f])
        nps::fuzz::require(index >= 0 && static_cast<std::size_t>(index) < mesh.vertices.size(),
                           "facet corners index existing vertices");
      nps::fuzz::require(mesh.facet_normals[f].allFinite() && std::abs(mesh.facet_normals[f].norm() - 1.0) < 1e-6,
                         "facet normals have unit length");
    }
    nps::fuzz::require(neighbours_agree(mesh), "a facet's neighbour has it as a neighbour");
    nps::fuzz::require(report.flipped_facets_repaired <= report.flipped_facets, "no more repairs than flips");
    nps::fuzz::require(std::isfinite(mesh.volume()), "the volume is finite");
  } catch (const nps::InputError&) {
  }
  return 0;
}
