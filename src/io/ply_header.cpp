// Checks a PLY header (format, elements, counts against the file size and limits) before assimp reads it.
#include "ply_header.hpp"

#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "nonplanar_slicer/common/error.hpp"

namespace nps {
namespace {

// Headers are a few hundred bytes; a file without 'end_header' this early is not a PLY.
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;

struct Element {
  std::string name;
  unsigned long long count = 0;
  long double min_bytes = 0;  // the least one element can take in the file
};

long double binary_size(const std::string& type) {
  static const std::map<std::string, int> sizes = {
      {"char", 1}, {"uchar", 1}, {"int8", 1}, {"uint8", 1}, {"short", 2}, {"ushort", 2}, {"int16", 2},
      {"uint16", 2}, {"int", 4}, {"uint", 4}, {"int32", 4}, {"uint32", 4}, {"float", 4}, {"float32", 4},
      {"double", 8}, {"float64", 8}};
  const auto found = sizes.find(type);
  return found == sizes.end() ? -1 : found->second;
}

std::string counted(const Element& e) {
  const std::string n = std::to_string(e.count);
  if (e.name == "vertex") return n + " vertices";
  if (e.name == "face") return n + " faces";
  return n + " '" + e.name + "' elements";
}

}  // namespace

void check_ply_header(const std::string& path, std::uintmax_t file_size, const MeshLimits& limits) {
  const std::string where = "mesh file '" + path + "'";
  std::ifstream in(path, std::ios::binary);
  std::string head(std::min<std::uintmax_t>(file_size, kMaxHeaderBytes), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.rfind("ply\n", 0) != 0 && head.rfind("ply\r\n", 0) != 0)
    throw InputError(where + " is not a PLY file: a PLY file starts with the line 'ply'");
  const std::size_t end = head.find("end_header");
  if (end == std::string::npos)
    throw InputError(where + " has no 'end_header' line in its first " + std::to_string(kMaxHeaderBytes / 1024) +
                     " KB; a PLY header lists its elements and properties and ends with 'end_header'");
  const std::size_t body_start = head.find('\n', end);
  const long double body_bytes =
      static_cast<long double>(file_size) - static_cast<long double>(body_start == std::string::npos ? head.size() : body_start + 1);

  std::istringstream lines(head.substr(0, end));
  std::string line, format;
  std::vector<Element> elements;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword.empty() || keyword == "ply" || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      words >> format;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        throw InputError(where + ": header line " + std::to_string(number) + " names the format '" + format +
                         "'; allowed ascii, binary_little_endian, binary_big_endian");
    } else if (keyword == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos || count.size() > 19)
        throw InputError(where + ": header line " + std::to_string(number) + " ('" + line.substr(0, 60) +
                         "') needs a whole number of elements");
      e.count = std::stoull(count);
      elements.push_back(e);
    } else if (keyword == "property") {
      if (elements.empty())
        throw InputError(where + ": header line " + std::to_string(number) + " has a property before any element");
      std::string type, count_type, index_type;
      words >> type;
      long double bytes = 0;
      if (type == "list") {
        words >> count_type >> index_type;
        // A face lists at least three corners.
        bytes = format == "ascii" ? 2 + 3 * 2 : binary_size(count_type) + 3 * binary_size(index_type);
        if (format != "ascii" && (binary_size(count_type) < 0 || binary_size(index_type) < 0)) bytes = -1;
      } else {
        bytes = format == "ascii" ? 2 : binary_size(type);
      }
      if (bytes < 0)
        throw InputError(where + ": header line " + std::to_string(number) + " ('" + line.substr(0, 60) +
                         "') names an unknown property type");
      elements.back().min_bytes += bytes;
    } else {
      throw InputError(where + ": header line " + std::to_string(number) + " ('" + line.substr(0, 60) +
                       "') is not a PLY header line (format, element, property, comment)");
    }
  }
  if (format.empty()) throw InputError(where + ": the header has no 'format' line");
  long double needed = 0;
  std::string announced;
  for (const Element& e : elements) {
    needed += static_cast<long double>(e.count) * e.min_bytes;
    announced += (announced.empty() ? "" : " and ") + counted(e);
  }
  if (needed > body_bytes)
    throw InputError(where + ": its header announces " + announced + ", at least " +
                     std::to_string(static_cast<unsigned long long>(needed)) + " bytes, but the file has " +
                     std::to_string(static_cast<long long>(body_bytes)) +
                     " bytes after the header (truncated, or the counts are wrong)");
  for (const Element& e : elements) {
    if (e.name == "face" && static_cast<long double>(e.count) > static_cast<long double>(limits.max_facets))
      throw InputError(where + " announces " + counted(e) + ", over the limit max_facets = " +
                       std::to_string(limits.max_facets) + "; raise the option max_facets to read it");
  }
}

}  // namespace nps
