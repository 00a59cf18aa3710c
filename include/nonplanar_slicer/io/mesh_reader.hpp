// Reads mesh files: STL (binary and ASCII) with our own fast reader, OBJ, PLY and 3MF via assimp.
#pragma once

#include <cstddef>
#include <string>

#include "nonplanar_slicer/geometry/triangle_mesh.hpp"

namespace nps {

// Bounds on untrusted files, checked before anything is allocated from a count in the file.
struct MeshLimits {
  long max_facets = 20000000;
  long max_file_size_mb = 2048;
};

// Reads the facets of 'path' as they are in the file. Throws InputError naming the file and
// the problem (missing, empty, truncated, facet count disagreeing with the file size, NaN or
// infinite coordinates, unknown format, over a limit).
FacetSoup read_mesh_file(const std::string& path, const MeshLimits& limits = {});

// STL from memory (binary or ASCII, detected); 'source' names the data in errors.
FacetSoup read_stl(const std::string& data, const std::string& source, const MeshLimits& limits = {});

// read_stl on 'size' bytes at 'bytes' (a mapped file, say) without copying them.
FacetSoup read_stl_bytes(const char* bytes, std::size_t size, const std::string& source,
                         const MeshLimits& limits = {});

// read_mesh_file + build_mesh.
TriangleMesh load_mesh(const std::string& path, MeshReport* report, const MeshLimits& limits = {});

// Writes 'mesh' as binary STL, or as ASCII STL when 'ascii'. Throws InputError when the file
// cannot be written.
void write_stl(const TriangleMesh& mesh, const std::string& path, bool ascii = false);

}  // namespace nps
