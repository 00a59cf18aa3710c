// Reads STL data (binary or ASCII, told apart by size and content) into a FacetSoup, fast and strictly.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"

namespace nps {
namespace {

constexpr std::size_t kBinaryHeaderBytes = 84;
constexpr std::size_t kBinaryFacetBytes = 50;

[[noreturn]] void fail(const std::string& source, const std::string& problem) {
  throw InputError("STL '" + source + "': " + problem);
}

// ASCII STL starts with "solid" and stays printable text; binary files may start with "solid"
// too, but their float bytes soon break the text.
bool looks_like_ascii(std::string_view data) {
  std::size_t start = 0;
  while (start < data.size() && std::isspace(static_cast<unsigned char>(data[start]))) ++start;
  if (data.compare(start, 5, "solid") != 0) return false;
  const std::size_t probe_end = std::min(data.size(), start + 1024);
  for (std::size_t i = start; i < probe_end; ++i) {
    const unsigned char c = static_cast<unsigned char>(data[i]);
    if (!std::isprint(c) && !std::isspace(c)) return false;
  }
  return true;
}

void check_facet_limit(std::size_t count, const std::string& source, const MeshLimits& limits) {
  if (static_cast<long double>(count) > static_cast<long double>(limits.max_facets))
    fail(source, "has " + std::to_string(count) + " facets, over the limit max_facets = " +
                     std::to_string(limits.max_facets) + "; raise the option max_facets to read it");
}

void check_finite(const std::array<Vec3f, 3>& corners, const Vec3f& normal, std::size_t facet, const std::string& source) {
  bool finite = normal.allFinite();
  for (const Vec3f& p : corners) finite = finite && p.allFinite();
  if (!finite)
    fail(source, "facet #" + std::to_string(facet + 1) +
                     " has a NaN or infinite coordinate; only finite numbers are allowed");
}

FacetSoup read_binary(std::string_view data, const std::string& source, const MeshLimits& limits) {
  if (data.size() < kBinaryHeaderBytes)
    fail(source, "is truncated: a binary STL needs an 84-byte header, the file has " + std::to_string(data.size()) +
                     " bytes");
  std::uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);
  // The count is checked against the size and the limit before anything is allocated from it.
  // The size comes first: a text file read as binary gives a random count, and "not an STL"
  // is the true problem, not "too many facets".
  const std::size_t expected = kBinaryHeaderBytes + kBinaryFacetBytes * static_cast<std::size_t>(count);
  const bool starts_as_text = looks_like_ascii(data.substr(0, 80)) || std::all_of(data.begin(), data.begin() + 84, [](char c) {
    return std::isprint(static_cast<unsigned char>(c)) || std::isspace(static_cast<unsigned char>(c));
  });
  if (expected > data.size() && starts_as_text)
    fail(source, "is not an STL: it is neither ASCII STL (facets inside 'solid' ... 'endsolid') nor binary STL "
                 "(its bytes 80..83 would announce " + std::to_string(count) + " facets, " + std::to_string(expected) +
                 " bytes, but the file has " + std::to_string(data.size()) + " bytes)");
  if (expected > data.size())
    fail(source, "is truncated or not an STL: its header announces " + std::to_string(count) + " facets (" +
                     std::to_string(expected) + " bytes) but the file has " + std::to_string(data.size()) + " bytes");
  check_facet_limit(count, source, limits);
  if (expected != data.size())
    fail(source, "facet count " + std::to_string(count) + " in the header disagrees with the file size: " +
                     std::to_string(count) + " facets need exactly " + std::to_string(expected) +
                     " bytes, the file has " + std::to_string(data.size()));
  if (count == 0) fail(source, "has no facets; a mesh needs at least one facet");

  FacetSoup soup;
  soup.facets.resize(count);
  soup.normals.resize(count);
  const char* record = data.data() + kBinaryHeaderBytes;
  for (std::size_t f = 0; f < count; ++f, record += kBinaryFacetBytes) {
    float values[12];
    std::memcpy(values, record, sizeof values);  // little-endian floats, as the format defines
    soup.normals[f] = Vec3f(values[0], values[1], values[2]);
    for (int c = 0; c < 3; ++c) soup.facets[f][static_cast<std::size_t>(c)] = Vec3f(values[3 + 3 * c], values[4 + 3 * c], values[5 + 3 * c]);
    check_finite(soup.facets[f], soup.normals[f], f, source);
  }
  return soup;
}

// Splits ASCII STL into words, keeping the line number for error messages.
class AsciiCursor {
 public:
  AsciiCursor(std::string_view data, const std::string& source) : data_(data), source_(source) {}

  bool at_end() {
    skip_space();
    return pos_ >= data_.size();
  }

  std::string_view next_word() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    return data_.substr(start, pos_ - start);
  }

  void expect(std::string_view keyword) {
    const std::string_view word = next_word();
    if (word != keyword) syntax_error("expected '" + std::string(keyword) + "'", word);
  }

  float next_float() {
    std::string_view word = next_word();
    if (!word.empty() && word.front() == '+') word.remove_prefix(1);  // from_chars rejects '+'
    float value = 0.0f;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (error != std::errc() || end != word.data() + word.size() || word.empty()) {
      // Out-of-range numbers count as infinite, so they get the NaN/inf message.
      if (error == std::errc::result_out_of_range) return INFINITY;
      syntax_error("expected a number", word);
    }
    return value;
  }

  // Skips the rest of the current line (the solid's name).
  void skip_line() {
    while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  }

  [[noreturn]] void syntax_error(const std::string& expectation, std::string_view found) {
    const std::string shown = found.empty() ? "the end of the file" : "'" + std::string(found.substr(0, 40)) + "'";
    fail(source_, "line " + std::to_string(line_) + ": " + expectation + " but found " + shown +
                      "; ASCII STL facets read 'facet normal nx ny nz', 'outer loop', three 'vertex x y z', "
                      "'endloop', 'endfacet' inside 'solid' ... 'endsolid'");
  }

 private:
  void skip_space() {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view data_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

FacetSoup read_ascii(std::string_view data, const std::string& source, const MeshLimits& limits) {
  FacetSoup soup;
  // About 250 bytes per facet; the reservation is bounded by the file size, not a number in it.
  const std::size_t estimate = std::min<std::size_t>(data.size() / 200, static_cast<std::size_t>(std::max(limits.max_facets, 0L)));
  soup.facets.reserve(estimate);
  soup.normals.reserve(estimate);
  AsciiCursor cursor(data, source);
  while (!cursor.at_end()) {
    cursor.expect("solid");
    cursor.skip_line();
    for (;;) {
      const std::string_view word = cursor.next_word();
      if (word == "endsolid") {
        cursor.skip_line();
        break;
      }
      if (word != "facet") cursor.syntax_error("expected 'facet' or 'endsolid'", word);
      cursor.expect("normal");
      Vec3f normal;
      for (int k = 0; k < 3; ++k) normal[k] = cursor.next_float();
      cursor.expect("outer");
      cursor.expect("loop");
      std::array<Vec3f, 3> corners;
      for (Vec3f& corner : corners) {
        cursor.expect("vertex");
        for (int k = 0; k < 3; ++k) corner[k] = cursor.next_float();
      }
      cursor.expect("endloop");
      cursor.expect("endfacet");
      check_finite(corners, normal, soup.facets.size(), source);
      soup.facets.push_back(corners);
      soup.normals.push_back(normal);
      check_facet_limit(soup.facets.size(), source, limits);
    }
  }
  if (soup.facets.empty()) fail(source, "has no facets; a mesh needs at least one facet");
  return soup;
}

}  // namespace

FacetSoup read_stl(const std::string& data, const std::string& source, const MeshLimits& limits) {
  return read_stl_bytes(data.data(), data.size(), source, limits);
}

FacetSoup read_stl_bytes(const char* bytes, std::size_t size, const std::string& source, const MeshLimits& limits) {
  const std::string_view data(bytes, size);
  if (data.empty()) fail(source, "is empty; an STL file holds at least one facet");
  bool size_fits_binary = false;
  if (data.size() >= kBinaryHeaderBytes) {
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);
    size_fits_binary = kBinaryHeaderBytes + kBinaryFacetBytes * static_cast<std::size_t>(count) == data.size();
  }
  if (looks_like_ascii(data)) {
    // A binary file whose header is text and whose size fits: trust the size over the header.
    if (size_fits_binary && data.find("endfacet") == std::string::npos) return read_binary(data, source, limits);
    return read_ascii(data, source, limits);
  }
  return read_binary(data, source, limits);
}

}  // namespace nps
