// Opens mesh files: checks the path and limits, reads STL itself and other formats through assimp.
#include <algorithm>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include "mesh_header_check.hpp"
#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "ply_header.hpp"

namespace nps {
namespace {

// Formats read through assimp; STL has its own reader.
constexpr const char* kAssimpExtensions[] = {".obj", ".ply", ".3mf", ".off", ".amf", ".dae", ".gltf", ".glb", ".fbx"};

std::string supported_formats() {
  std::string list = ".stl";
  for (const char* extension : kAssimpExtensions) list += std::string(", ") + extension;
  return list;
}

std::string lower_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::uintmax_t checked_file_size(const std::string& path, const MeshLimits& limits) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status))
    throw InputError("mesh file '" + path + "' does not exist; give the path of an existing mesh file (" +
                     supported_formats() + ")");
  if (!std::filesystem::is_regular_file(status))
    throw InputError("mesh file '" + path + "' is not a regular file; give the path of a mesh file");
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) throw InputError("mesh file '" + path + "' cannot be read: " + error.message());
  if (size == 0) throw InputError("mesh file '" + path + "' is empty; a mesh file holds at least one facet");
  const std::uintmax_t limit = static_cast<std::uintmax_t>(std::max(limits.max_file_size_mb, 0L)) * 1024 * 1024;
  if (size > limit) {
    char megabytes[32];
    std::snprintf(megabytes, sizeof megabytes, "%.1f", static_cast<double>(size) / (1024.0 * 1024.0));
    throw InputError("mesh file '" + path + "' is " + megabytes + " MB, over the limit max_file_size_mb = " +
                     std::to_string(limits.max_file_size_mb) + " MB; raise the option max_file_size_mb to read it");
  }
  return size;
}

// Reads an STL file through a read-only mapping: the big files are read once, never copied.
FacetSoup read_stl_file(const std::string& path, std::uintmax_t size, const MeshLimits& limits) {
  const int descriptor = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (descriptor < 0) throw InputError("mesh file '" + path + "' cannot be opened: " + std::strerror(errno));
  void* mapped = ::mmap(nullptr, static_cast<std::size_t>(size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, descriptor, 0);
  const int map_errno = errno;
  ::close(descriptor);
  if (mapped == MAP_FAILED)
    throw InputError("mesh file '" + path + "' cannot be read: " + std::strerror(map_errno));
  try {
    FacetSoup soup = read_stl_bytes(static_cast<const char*>(mapped), static_cast<std::size_t>(size), path, limits);
    ::munmap(mapped, static_cast<std::size_t>(size));
    return soup;
  } catch (...) {
    ::munmap(mapped, static_cast<std::size_t>(size));
    throw;
  }
}

// Rejects faces without corners and sets each mesh's primitive types from its faces. Debian's
// assimp keeps its internal asserts, and its triangulation aborts the process when a mesh is
// marked as holding polygons it does not hold, or holds faces of no corners at all (a PLY face
// line cut short, found by fuzz_mesh_file).
void check_faces(aiScene& scene, const std::string& path) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    aiMesh& mesh = *scene.mMeshes[m];
    unsigned types = 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const unsigned n = mesh.mFaces[f].mNumIndices;
      if (n == 0 || !mesh.mFaces[f].mIndices)
        throw InputError("mesh file '" + path + "': face #" + std::to_string(f + 1) +
                         " has no corners; a face lists its corners, three or more for a surface");
      types |= n == 1 ? aiPrimitiveType_POINT
                      : n == 2 ? aiPrimitiveType_LINE : n == 3 ? aiPrimitiveType_TRIANGLE : aiPrimitiveType_POLYGON;
    }
    mesh.mPrimitiveTypes = types;
  }
}

FacetSoup read_with_assimp(const std::string& path, const MeshLimits& limits) {
  Assimp::Importer importer;
  // Validation turns broken structures (indices past the vertices, faces without indices) into an
  // error before a post-processing step trips over them: an OFF file with a NUL inside a face
  // (found by fuzz_mesh_file) left a face without indices, and triangulation aborted the process
  // in an assert.
  const aiScene* imported = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (!imported || !imported->mRootNode)
    throw InputError("mesh file '" + path + "' cannot be read: " + importer.GetErrorString());
  // The importer owns the scene and the post-processing below changes it in place anyway.
  check_faces(*const_cast<aiScene*>(imported), path);
  // Pre-transforming bakes the node transforms in, so the facets land where the file places them.
  const aiScene* scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                      aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode)
    throw InputError("mesh file '" + path + "' cannot be read: " + importer.GetErrorString());
  std::size_t triangle_count = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f)
      if (scene->mMeshes[m]->mFaces[f].mNumIndices == 3) ++triangle_count;
  if (triangle_count == 0)
    throw InputError("mesh file '" + path + "' has no triangles; a mesh needs at least one facet");
  if (static_cast<long double>(triangle_count) > static_cast<long double>(limits.max_facets))
    throw InputError("mesh file '" + path + "' has " + std::to_string(triangle_count) +
                     " facets, over the limit max_facets = " + std::to_string(limits.max_facets) +
                     "; raise the option max_facets to read it");
  FacetSoup soup;
  soup.facets.reserve(triangle_count);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      std::array<Vec3f, 3> corners;
      for (int c = 0; c < 3; ++c) {
        if (face.mIndices[c] >= mesh->mNumVertices)
          throw InputError("mesh file '" + path + "': a face refers to vertex " + std::to_string(face.mIndices[c]) +
                           " of a mesh with " + std::to_string(mesh->mNumVertices) + " vertices");
        const aiVector3D& p = mesh->mVertices[face.mIndices[c]];
        corners[static_cast<std::size_t>(c)] = Vec3f(p.x, p.y, p.z);
        if (!corners[static_cast<std::size_t>(c)].allFinite())
          throw InputError("mesh file '" + path + "': facet #" + std::to_string(soup.facets.size() + 1) +
                           " has a NaN or infinite coordinate; only finite numbers are allowed");
      }
      soup.facets.push_back(corners);
    }
  }
  // Facet normals come from the winding; vertex normals of other formats are not facet normals.
  soup.normals.assign(soup.facets.size(), Vec3f::Zero());
  return soup;
}

}  // namespace

FacetSoup read_mesh_file(const std::string& path, const MeshLimits& limits) {
  const std::string extension = lower_extension(path);
  const bool assimp_format = std::find_if(std::begin(kAssimpExtensions), std::end(kAssimpExtensions),
                                          [&](const char* e) { return extension == e; }) != std::end(kAssimpExtensions);
  if (extension != ".stl" && !assimp_format)
    throw InputError("mesh file '" + path + "' has the unknown extension '" + extension +
                     "'; supported formats are " + supported_formats());
  const std::uintmax_t size = checked_file_size(path, limits);
  if (extension == ".ply") check_ply_header(path, size, limits);
  if (assimp_format) {
    check_mesh_header(path, extension, size);
    return read_with_assimp(path, limits);
  }
  return read_stl_file(path, size, limits);
}

TriangleMesh load_mesh(const std::string& path, MeshReport* report, const MeshLimits& limits) {
  const FacetSoup soup = read_mesh_file(path, limits);
  try {
    return build_mesh(soup, report);
  } catch (const InputError& error) {
    throw InputError("mesh file '" + path + "': " + error.what());
  }
}

}  // namespace nps
