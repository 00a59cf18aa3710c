// libFuzzer target: read_mesh_file and load_mesh on every format we accept (STL ourselves, the
// others through assimp), with the bytes written to a file whose extension the first byte picks.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "fuzz/fuzz_check.hpp"
#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"

namespace {

// Our extensions, plus one we refuse and upper case, so the extension check is fuzzed too.
constexpr const char* kExtensions[] = {".stl", ".obj", ".ply", ".3mf", ".off", ".amf", ".dae",
                                       ".gltf", ".glb", ".fbx", ".STL", ".Obj", ".step", ""};

// One folder per process; libFuzzer's -jobs run several processes side by side.
const std::string& fuzz_folder() {
  static const std::string folder = [] {
    char pattern[] = "/tmp/nps_mesh_fuzz_XXXXXX";
    const char* made = ::mkdtemp(pattern);
    if (!made) std::abort();
    return std::string(made);
  }();
  return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t pick = data[0] % (sizeof kExtensions / sizeof kExtensions[0]);
  const std::string path = fuzz_folder() + "/mesh" + kExtensions[pick];
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  nps::MeshLimits limits;
  limits.max_facets = 2000;
  limits.max_file_size_mb = 1;
  try {
    nps::MeshReport report;
    const nps::TriangleMesh mesh = nps::load_mesh(path, &report, limits);
    nps::fuzz::require(mesh.facet_count() > 0, "a loaded mesh has facets");
    nps::fuzz::require(mesh.facet_count() <= static_cast<std::size_t>(limits.max_facets), "facet limit holds");
    for (const auto& facet : mesh.facets)
      for (int index : facet)
        nps::fuzz::require(index >= 0 && static_cast<std::size_t>(index) < mesh.vertices.size(),
                           "facet corners index existing vertices");
    for (const nps::Vec3& vertex : mesh.vertices) nps::fuzz::require(vertex.allFinite(), "vertices are finite");
  } catch (const nps::InputError&) {
  }
  ::unlink(path.c_str());
  return 0;
}
