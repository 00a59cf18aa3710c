// Checks PLY and OFF headers (their syntax, and their counts against the file size) before assimp reads them.
#pragma once

#include <cstdint>
#include <string>

namespace nps {

// Throws InputError naming 'path' when the header of the PLY or OFF file 'path' (of 'file_size'
// bytes; 'extension' in lower case) declares more elements than the file has room for: assimp
// allocates arrays sized by these counts before it reads a single element, so a 300-byte file
// announcing four billion vertices would ask for 48 GB. A PLY header must also hold only the
// lines the format defines, up to end_header: assimp 5.2's PLY reader never returns on some
// others. Other formats pass unchecked.
void check_mesh_header(const std::string& path, const std::string& extension, std::uintmax_t file_size);

}  // namespace nps
