// The PLY header check that runs before assimp sees a PLY file (internal to src/io).
#pragma once

#include <cstdint>
#include <string>

#include "nonplanar_slicer/io/mesh_reader.hpp"

namespace nps {

// Reads the header of the PLY file 'path' ('file_size' bytes) and throws InputError when it is
// unreadable or its element counts cannot fit in the file or exceed 'limits'. Assimp allocates
// from these counts and loops forever on some broken headers, so they are judged here first.
void check_ply_header(const std::string& path, std::uintmax_t file_size, const MeshLimits& limits);

}  // namespace nps
