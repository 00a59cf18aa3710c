// libFuzzer target: our STL reader (binary and ASCII) on arbitrary bytes.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_check.hpp"
#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A small facet limit keeps the ASCII path from growing without bound on long inputs while
  // still letting the limit check itself be reached.
  nps::MeshLimits limits;
  limits.max_facets = 1000;
  try {
    const nps::FacetSoup soup = nps::read_stl_bytes(reinterpret_cast<const char*>(data), size, "fuzz.stl", limits);
    // What build_mesh and the user rely on: a normal per facet, at least one facet, finite
    // numbers only, and never more facets than allowed.
    nps::fuzz::require(!soup.facets.empty(), "a read STL has at least one facet");
    nps::fuzz::require(soup.normals.size() == soup.facets.size(), "one normal per facet");
    nps::fuzz::require(soup.facets.size() <= static_cast<std::size_t>(limits.max_facets), "facet limit holds");
    for (std::size_t f = 0; f < soup.facets.size(); ++f) {
      nps::fuzz::require(soup.normals[f].allFinite(), "normals are finite");
      for (const nps::Vec3f& corner : soup.facets[f]) nps::fuzz::require(corner.allFinite(), "corners are finite");
    }
  } catch (const nps::InputError&) {
    // Bad input answered with a message: what the reader must do.
  }
  return 0;
}
