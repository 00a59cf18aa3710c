// Writes a TriangleMesh as binary or ASCII STL, through a temporary file so no partial file remains.
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"

namespace nps {
namespace {

std::string binary_stl(const TriangleMesh& mesh) {
  const std::uint32_t count = static_cast<std::uint32_t>(mesh.facets.size());
  std::string data(84 + 50 * static_cast<std::size_t>(count), '\0');
  const char header[] = "binary STL written by nonplanar_slicer";
  std::memcpy(&data[0], header, sizeof header - 1);
  std::memcpy(&data[80], &count, 4);
  char* record = &data[84];
  for (std::size_t f = 0; f < mesh.facets.size(); ++f, record += 50) {
    float values[12];
    const Vec3 normal = f < mesh.facet_normals.size() ? mesh.facet_normals[f] : Vec3::Zero();
    for (int k = 0; k < 3; ++k) values[k] = static_cast<float>(normal[k]);
    for (int c = 0; c < 3; ++c) {
      const Vec3 p = mesh.corner(f, c);
      for (int k = 0; k < 3; ++k) values[3 + 3 * c + k] = static_cast<float>(p[k]);
    }
    std::memcpy(record, values, sizeof values);  // the 2 attribute bytes stay zero
  }
  return data;
}

std::string ascii_stl(const TriangleMesh& mesh) {
  std::string data = "solid nonplanar_slicer\n";
  data.reserve(mesh.facets.size() * 260 + 64);
  char line[160];
  // %.9g prints every float exactly, so reading the file back gives the same coordinates.
  for (std::size_t f = 0; f < mesh.facets.size(); ++f) {
    const Vec3 n = f < mesh.facet_normals.size() ? mesh.facet_normals[f] : Vec3::Zero();
    std::snprintf(line, sizeof line, "  facet normal %.9g %.9g %.9g\n    outer loop\n", static_cast<float>(n.x()),
                  static_cast<float>(n.y()), static_cast<float>(n.z()));
    data += line;
    for (int c = 0; c < 3; ++c) {
      const Vec3 p = mesh.corner(f, c);
      std::snprintf(line, sizeof line, "      vertex %.9g %.9g %.9g\n", static_cast<float>(p.x()),
                    static_cast<float>(p.y()), static_cast<float>(p.z()));
      data += line;
    }
    data += "    endloop\n  endfacet\n";
  }
  data += "endsolid nonplanar_slicer\n";
  return data;
}

}  // namespace

void write_stl(const TriangleMesh& mesh, const std::string& path, bool ascii) {
  const std::string data = ascii ? ascii_stl(mesh) : binary_stl(mesh);
  const std::filesystem::path target(path);
  // The temporary sits beside the target so the final rename stays on one file system.
  const std::filesystem::path temporary =
      target.parent_path() / ("." + target.filename().string() + ".partial-" + std::to_string(::getpid()));
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (!file)
    throw InputError("cannot write mesh file '" + path + "': " + std::strerror(errno) +
                     "; the folder must exist and be writable");
  const bool written = std::fwrite(data.data(), 1, data.size(), file) == data.size();
  const int write_errno = errno;
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::remove(temporary.c_str());
    throw InputError("cannot write mesh file '" + path + "': " + std::strerror(write_errno) +
                     " (disk full or quota exceeded?)");
  }
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    const int rename_errno = errno;
    std::remove(temporary.c_str());
    throw InputError("cannot write mesh file '" + path + "': " + std::strerror(rename_errno));
  }
}

}  // namespace nps
