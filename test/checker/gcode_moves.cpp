// Parses G-code text into straight moves, independently of src/gcode, so a bug there cannot hide from the checker.
#include "checker/gcode_moves.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace nps::check {
namespace {

std::string trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

double number(const std::string& text, int line, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || !std::isfinite(v))
    throw std::invalid_argument("G-code line " + std::to_string(line) + ": " + what + " '" + text +
                                "' is not a finite number");
  return v;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

struct ReaderState {
  Vec3 position = Vec3::Zero();
  double e = 0.0;
  bool relative_xyz = false, relative_e = false;
  double width = 0.0;
  double height = 0.0;  // 0 until a ;HEIGHT: comment
  int surface = -1;
  double depth = 0.0;
  int role = -1;
  double layer_z = 0.0, layer_height = 0.0;
  bool layer_height_pending = false;  // a ;LAYER_CHANGE waits for its ;HEIGHT:
};

void read_comment(const std::string& comment, int line, ReaderState& s, MoveList& out) {
  if (comment == "LAYER_CHANGE") {
    ++out.layer_changes;
    s.layer_height_pending = true;
  } else if (starts_with(comment, "Z:")) {
    s.layer_z = number(trim(comment.substr(2)), line, "layer Z");
  } else if (starts_with(comment, "HEIGHT:")) {
    if (s.layer_height_pending) s.layer_height = number(trim(comment.substr(7)), line, "layer height");
    s.layer_height_pending = false;
  } else if (starts_with(comment, "TYPE:")) {
    const std::string role = comment.substr(5);
    s.role = -1;
    for (std::size_t i = 0; i < out.roles.size(); ++i)
      if (out.roles[i] == role) s.role = static_cast<int>(i);
    if (s.role < 0) {
      s.role = static_cast<int>(out.roles.size());
      out.roles.push_back(role);
    }
  } else if (starts_with(comment, "WIDTH:")) {
    s.width = number(trim(comment.substr(6)), line, "width");
    if (!(s.width > 0.0)) throw std::invalid_argument("G-code line " + std::to_string(line) + ": width must be > 0 mm");
  } else if (starts_with(comment, "HEIGHT:")) {
    s.height = number(trim(comment.substr(7)), line, "height");
    if (!(s.height > 0.0)) throw std::invalid_argument("G-code line " + std::to_string(line) + ": height must be > 0 mm");
  } else if (starts_with(comment, "NONPLANAR:")) {
    const std::string rest = trim(comment.substr(10));
    if (rest == "none") {
      s.surface = -1;
      s.depth = 0.0;
      return;
    }
    std::istringstream words(rest);
    std::string w1, id, w2, depth;
    words >> w1 >> id >> w2 >> depth;
    if (w1 != "surface" || w2 != "depth")
      throw std::invalid_argument("G-code line " + std::to_string(line) +
                                  ": expected ';NONPLANAR:surface <id> depth <mm>' or ';NONPLANAR:none', got ';" +
                                  comment + "'");
    s.surface = static_cast<int>(number(id, line, "surface id"));
    s.depth = number(depth, line, "depth");
  }
}

void read_command(const std::string& code, int line, ReaderState& s, MoveList& out) {
  std::istringstream words(code);
  std::string command;
  words >> command;
  for (char& c : command) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  bool has[4] = {false, false, false, false};
  double value[4] = {0, 0, 0, 0};
  std::string word;
  while (words >> word) {
    const char axis = static_cast<char>(std::toupper(static_cast<unsigned char>(word[0])));
    const int k = axis == 'X' ? 0 : axis == 'Y' ? 1 : axis == 'Z' ? 2 : axis == 'E' ? 3 : -1;
    if (k < 0) continue;
    has[k] = true;
    value[k] = word.size() > 1 ? number(word.substr(1), line, std::string(1, axis) + " value") : 0.0;
  }
  if (command == "G90") {
    s.relative_xyz = s.relative_e = false;
  } else if (command == "G91") {
    s.relative_xyz = s.relative_e = true;
  } else if (command == "M82") {
    s.relative_e = false;
  } else if (command == "M83") {
    s.relative_e = true;
  } else if (command == "G92") {
    const bool any = has[0] || has[1] || has[2] || has[3];
    for (int k = 0; k < 3; ++k)
      if (has[k] || !any) s.position[k] = has[k] ? value[k] : 0.0;
    if (has[3] || !any) s.e = has[3] ? value[3] : 0.0;
  } else if (command == "G28") {
    const bool any = has[0] || has[1] || has[2];
    for (int k = 0; k < 3; ++k)
      if (has[k] || !any) s.position[k] = 0.0;
  } else if (command == "G0" || command == "G1") {
    Vec3 to = s.position;
    for (int k = 0; k < 3; ++k)
      if (has[k]) to[k] = s.relative_xyz ? s.position[k] + value[k] : value[k];
    double e = s.e;
    if (has[3]) e = s.relative_e ? s.e + value[3] : value[3];
    Move m;
    m.line = line;
    m.from = s.position;
    m.to = to;
    m.extrusion = e - s.e > 1e-9 && (to - s.position).head<2>().norm() > 1e-9;
    m.filament_mm = e - s.e;
    m.width_mm = s.width;
    m.height_mm = s.height;
    m.surface = s.surface;
    m.depth_mm = s.depth;
    m.role = s.role;
    m.layer_z_mm = s.layer_z;
    m.layer_height_mm = s.layer_height;
    s.position = to;
    s.e = e;
    if ((m.to - m.from).norm() > 1e-12) out.moves.push_back(m);
  }
}

}  // namespace

MoveList read_moves(const std::string& gcode, double default_width_mm) {
  MoveList out;
  ReaderState s;
  s.width = default_width_mm;
  std::istringstream text(gcode);
  std::string raw;
  int line = 0;
  while (std::getline(text, raw)) {
    ++line;
    const std::size_t semicolon = raw.find(';');
    const std::string code = trim(raw.substr(0, semicolon));
    if (!code.empty())
      read_command(code, line, s, out);
    else if (semicolon != std::string::npos)
      read_comment(trim(raw.substr(semicolon + 1)), line, s, out);
  }
  return out;
}

}  // namespace nps::check
