// check_mesh_header: PLY headers hold only the format's lines, and PLY and OFF counts fit the bytes that follow them.
#include "mesh_header_check.hpp"

#include <cctype>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "nonplanar_slicer/common/error.hpp"

namespace nps {
namespace {

// Headers are short; what lies past this is element data, not counts.
constexpr std::size_t kHeaderBytes = 64 * 1024;

std::string read_head(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::string head(kHeaderBytes, '\0');
  file.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(file.gcount()));
  return head;
}

// The count as written, or nothing when it is no plain decimal (assimp then reports the syntax).
std::optional<std::uint64_t> parse_count(const std::string& word) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error == std::errc::result_out_of_range) return UINT64_MAX;
  if (error != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return value;
}

[[noreturn]] void fail_count(const std::string& path, const std::string& format, std::uint64_t count,
                             const std::string& what, std::uintmax_t file_size, const std::string& why) {
  throw InputError("mesh file '" + path + "': its " + format + " header declares " + std::to_string(count) + " " +
                   what + ", but the file has only " + std::to_string(file_size) + " bytes (" + why +
                   "); the counts must match the data that follows");
}

[[noreturn]] void fail_ply_line(const std::string& path, std::size_t number, const std::string& line) {
  throw InputError("mesh file '" + path + "': PLY header line " + std::to_string(number) + " '" + line.substr(0, 40) +
                   "' is none of ply, format, comment, obj_info, element, property, end_header");
}

// "element <name> <count>" lines, each followed by its "property" lines, up to "end_header".
// Every property of every element takes at least one byte, in binary and in ASCII files.
void check_ply(const std::string& path, const std::string& head, std::uintmax_t file_size) {
  std::istringstream lines(head);
  std::string line;
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t properties = 0;
  bool in_element = false;
  const auto close_element = [&] {
    if (!in_element) return;
    const std::uint64_t per_element = properties == 0 ? 1 : properties;
    if (count > file_size / per_element)
      fail_count(path, "PLY", count, "'" + name + "' elements", file_size,
                 "each of their " + std::to_string(per_element) + " properties takes at least one byte");
    in_element = false;
  };
  std::size_t number = 0;
  bool ended = false;
  while (!ended && std::getline(lines, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (number == 1 && keyword != "ply")
      throw InputError("mesh file '" + path + "' does not start with 'ply'; a PLY file does");
    ended = keyword == "end_header";
    if (keyword == "property") ++properties;
    const bool known = keyword == "ply" || keyword == "format" || keyword == "comment" || keyword == "obj_info" ||
                       keyword == "element" || keyword == "property" || ended;
    if (!known) fail_ply_line(path, number, line);
    if (keyword != "element") continue;
    close_element();
    std::string count_word;
    words >> name >> count_word;
    const std::optional<std::uint64_t> parsed = parse_count(count_word);
    if (!parsed) continue;
    count = *parsed;
    properties = 0;
    in_element = true;
  }
  if (!ended)
    throw InputError("mesh file '" + path + "': the PLY header has no end_header line in its first " +
                     std::to_string(kHeaderBytes / 1024) + " KB");
  close_element();
}

// "[ST][C][N][4]OFF" then "<vertices> <faces> <edges>" (comments start with '#'). A vertex is at
// least three numbers and a face at least four, each a digit and a separator.
void check_off(const std::string& path, const std::string& head, std::uintmax_t file_size) {
  std::istringstream lines(head);
  std::string line;
  std::vector<std::string> words;
  while (words.size() < 3 && std::getline(lines, line)) {
    const std::size_t hash = line.find('#');
    std::istringstream in(line.substr(0, hash));
    std::string word;
    while (in >> word) {
      if (words.empty() && word.size() >= 3 && word.compare(word.size() - 3, 3, "OFF") == 0) {
        words.push_back("");  // the keyword, possibly with the counts after it on the same line
        continue;
      }
      if (!words.empty()) words.push_back(word);
    }
  }
  if (words.size() < 3) return;
  const std::optional<std::uint64_t> vertices = parse_count(words[1]);
  const std::optional<std::uint64_t> faces = parse_count(words[2]);
  if (vertices && *vertices > file_size / 6)
    fail_count(path, "OFF", *vertices, "vertices", file_size, "a vertex takes at least 6 bytes");
  if (faces && *faces > file_size / 8)
    fail_count(path, "OFF", *faces, "faces", file_size, "a face takes at least 8 bytes");
}

}  // namespace

void check_mesh_header(const std::string& path, const std::string& extension, std::uintmax_t file_size) {
  if (extension == ".ply") check_ply(path, read_head(path), file_size);
  if (extension == ".off") check_off(path, read_head(path), file_size);
}

}  // namespace nps
