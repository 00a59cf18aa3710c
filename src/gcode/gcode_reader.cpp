// read_gcode: Marlin G-code text to moves with absolute filament positions and slicer tags.
#include "nonplanar_slicer/gcode/gcode_reader.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>

#include "nonplanar_slicer/common/error.hpp"

namespace nps {

namespace {

constexpr double kMarlinDefaultFeedrateMmS = 25.0;
constexpr double kMmPerInch = 25.4;

struct Word {
  char letter;
  double value;
};

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

bool starts_with(const std::string& text, const char* prefix) { return text.rfind(prefix, 0) == 0; }

// The state of a Marlin machine that reading G-code changes.
class GcodeReading {
 public:
  explicit GcodeReading(std::string source) : source_(std::move(source)) {}

  void read_line(const std::string& raw, int line_number) {
    line_ = line_number;
    std::string code_part = raw;
    const std::size_t semicolon = raw.find(';');
    if (semicolon != std::string::npos) {
      read_comment(trim(raw.substr(semicolon + 1)), trim(raw.substr(0, semicolon)).empty());
      code_part = raw.substr(0, semicolon);
    }
    code_part = strip_line_number_and_checksum(trim(code_part));
    if (code_part.empty()) return;
    read_command(code_part);
  }

  ParsedGcode take() {
    result_.end_position = position_;
    return std::move(result_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(source_ + ": line " + std::to_string(line_) + ": " + problem);
  }

  // Only whole-line comments carry slicer tags, as PrusaSlicer writes them.
  void read_comment(const std::string& comment, bool whole_line) {
    if (!whole_line) return;
    if (comment == "LAYER_CHANGE") {
      ++layer_;
      ++result_.layer_count;
    } else if (starts_with(comment, "TYPE:")) {
      type_ = comment.substr(5);
    } else if (starts_with(comment, "WIDTH:")) {
      width_mm_ = parse_number(comment.substr(6), "the ;WIDTH: comment");
    }
  }

  std::string strip_line_number_and_checksum(std::string text) const {
    const std::size_t star = text.find('*');
    if (star != std::string::npos) text = trim(text.substr(0, star));
    if (!text.empty() && (text[0] == 'N' || text[0] == 'n')) {
      std::size_t end = 1;
      while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
      text = trim(text.substr(end));
    }
    return text;
  }

  double parse_number(const std::string& text, const std::string& what) const {
    double value = 0.0;
    const char* begin = text.data();
    if (!text.empty() && text[0] == '+') ++begin;
    const char* end = text.data() + text.size();
    const auto result = std::from_chars(begin, end, value);
    if (text.empty() || result.ec != std::errc() || result.ptr != end || !std::isfinite(value)) {
      fail("bad number '" + text + "' for " + what);
    }
    return value;
  }

  // Splits "G1X10.5 Y-2 E.3" into letter/number words; G-code allows words without spaces.
  std::vector<Word> parse_words(const std::string& text) const {
    std::vector<Word> words;
    std::size_t i = 0;
    while (i < text.size()) {
      if (std::isspace(static_cast<unsigned char>(text[i]))) {
        ++i;
        continue;
      }
      const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(text[i])));
      if (!std::isalpha(static_cast<unsigned char>(letter))) {
        fail("expected a letter, got '" + std::string(1, text[i]) + "' in '" + text + "'");
      }
      std::size_t end = ++i;
      if (end < text.size() && std::isalpha(static_cast<unsigned char>(text[end]))) {
        const std::size_t garbage_end = text.find_first_of(" \t", end);
        fail("bad number '" + text.substr(end, garbage_end - end) + "' for " + letter);
      }
      while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) ||
                                   text[end] == '.' || text[end] == '-' || text[end] == '+')) {
        ++end;
      }
      const std::string number = text.substr(i, end - i);
      // A bare letter (G28 X) means the axis is named without a value.
      words.push_back({letter, number.empty() ? 0.0 : parse_number(number, std::string(1, letter))});
      i = end;
    }
    return words;
  }

  void read_command(const std::string& text) {
    const char first = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
    std::size_t code_end = 1;
    while (code_end < text.size() && (std::isdigit(static_cast<unsigned char>(text[code_end])) ||
                                      text[code_end] == '.')) {
      ++code_end;
    }
    // Marlin reads G01 as G1: leading zeros of the number do not count.
    std::string number = text.substr(1, code_end - 1);
    while (number.size() > 1 && number[0] == '0' && number[1] != '.') number.erase(0, 1);
    const std::string code = std::string(1, first) + number;
    if (code == "G0" || code == "G1") return read_move(parse_words(text.substr(code_end)));
    if (code == "G2" || code == "G3" || code == "G5") {
      fail(code + " arcs and curves are not supported; only straight G0/G1 moves");
    }
    if (code == "G92") set_position(parse_words(text.substr(code_end)));
    if (code == "G28") home(parse_words(text.substr(code_end)));
    if (code == "G90") relative_xyz_ = false;
    if (code == "G91") relative_xyz_ = true;
    if (code == "M82") relative_e_mode_ = false;
    if (code == "M83") relative_e_mode_ = true;
    if (code == "G20") mm_per_unit_ = kMmPerInch;
    if (code == "G21") mm_per_unit_ = 1.0;
    result_.commands.push_back({line_, code, text, result_.moves.size()});
  }

  void read_move(const std::vector<Word>& words) {
    Vec3 target = position_;
    double filament = 0.0;
    const bool relative_e = relative_xyz_ || relative_e_mode_;
    for (const Word& word : words) {
      const double value = word.value * mm_per_unit_;
      switch (word.letter) {
        case 'X': target.x() = relative_xyz_ ? target.x() + value : value; break;
        case 'Y': target.y() = relative_xyz_ ? target.y() + value : value; break;
        case 'Z': target.z() = relative_xyz_ ? target.z() + value : value; break;
        case 'E':
          filament = relative_e ? value : value - e_register_;
          e_register_ += filament;
          break;
        case 'F':
          // A positive F so small that mm/s rounds to 0 would make every later move take forever.
          if (word.value <= 0.0 || value / 60.0 <= 0.0) fail("feedrate F must be above 0");
          feedrate_mm_s_ = value / 60.0;
          break;
        default: break;  // S, P, ... of firmware extensions do not move anything
      }
    }
    // Each number is finite, but relative moves, inches and E add up: the estimate and the
    // printed-height map cannot work with a head at infinity.
    if (!target.allFinite() || !std::isfinite(e_register_) || !std::isfinite(e_total_ + filament))
      fail("the move takes a coordinate or E beyond the range of numbers; positions must stay finite");
    const bool moves_axis = target != position_;
    if (!moves_axis && filament == 0.0) return;
    GcodeMove move;
    move.from = position_;
    move.to = target;
    move.e_from = e_total_;
    e_total_ += filament;
    move.e_to = e_total_;
    move.feedrate_mm_s = feedrate_mm_s_;
    move.classify(moves_axis);
    move.type = type_;
    move.layer = layer_;
    move.width_mm = width_mm_;
    move.line = line_;
    result_.moves.push_back(std::move(move));
    position_ = target;
  }

  void set_position(const std::vector<Word>& words) {
    if (words.empty()) {
      position_ = Vec3::Zero();
      e_register_ = 0.0;
    }
    for (const Word& word : words) {
      const double value = word.value * mm_per_unit_;
      if (word.letter == 'X') position_.x() = value;
      if (word.letter == 'Y') position_.y() = value;
      if (word.letter == 'Z') position_.z() = value;
      if (word.letter == 'E') e_register_ = value;
    }
    if (!position_.allFinite() || !std::isfinite(e_register_))
      fail("G92 sets a coordinate or E beyond the range of numbers; positions must stay finite");
  }

  // Homing puts the named axes (all when none is named) at 0; the value after a letter is ignored.
  void home(const std::vector<Word>& words) {
    bool any = false;
    for (const Word& word : words) {
      if (word.letter == 'X') position_.x() = 0.0, any = true;
      if (word.letter == 'Y') position_.y() = 0.0, any = true;
      if (word.letter == 'Z') position_.z() = 0.0, any = true;
    }
    if (!any) position_ = Vec3::Zero();
  }

  std::string source_;
  ParsedGcode result_;
  int line_ = 0;
  Vec3 position_ = Vec3::Zero();
  double e_register_ = 0.0;  // the E the firmware holds (G92 changes it)
  double e_total_ = 0.0;     // filament since the start
  double feedrate_mm_s_ = kMarlinDefaultFeedrateMmS;
  double mm_per_unit_ = 1.0;
  bool relative_xyz_ = false;
  bool relative_e_mode_ = false;
  std::string type_;
  int layer_ = -1;
  double width_mm_ = 0.0;
};

}  // namespace

ParsedGcode read_gcode(std::istream& in, const std::string& source) {
  GcodeReading reading(source);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) reading.read_line(line, ++line_number);
  if (in.bad()) throw InputError(source + ": could not be read");
  return reading.take();
}

ParsedGcode read_gcode_text(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  return read_gcode(in, source);
}

}  // namespace nps
