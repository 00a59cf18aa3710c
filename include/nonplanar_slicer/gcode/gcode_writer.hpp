// Writes G-code lines with compact, deterministic numbers and remembers the moves it wrote.
#pragma once

#include <array>
#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "nonplanar_slicer/gcode/gcode_move.hpp"

namespace nps {

// Coordinates are written with 3 decimals, E with 5, F in whole mm/min; the position it keeps
// is the rounded one the printer sees, so recorded moves equal what a reader gets back.
class GcodeWriter {
 public:
  GcodeWriter(std::ostream& out, bool relative_e);

  // false: only the moves are recorded and lines counted; no text is made (a pass that only
  // times the print).
  void set_text_wanted(bool wanted) { text_wanted_ = wanted; }
  // Room for 'count' recorded moves, so a long print does not copy them over and over.
  void reserve_moves(std::size_t count) { moves_.reserve(count); }

  // Writes 'text' as it is, one line per '\n' (a missing final newline is added).
  void write_lines(const std::string& text);
  void write_line(const std::string& line);

  // Tags the following moves (the reader would learn these from ;TYPE: and ;WIDTH:).
  void set_type(const std::string& type) { type_ = type; }
  void set_width(double width_mm) { width_mm_ = width_mm; }
  void set_layer(int layer) { layer_ = layer; }

  // Where the head is believed to be after the start G-code (for the recorded moves only:
  // an axis is written in full the first time whatever the belief).
  void assume_position(const Vec3& position);

  // Writes "G1 X.. Y.. Z.. E.. F.." with only the axes that change and F only when it
  // changes. Axes never written before are always written.
  void move_to(const Vec3& target, double filament_mm, double feedrate_mm_s);
  void move_z(double z_mm, double feedrate_mm_s);

  // Pulls 'length_mm' of filament back, or pushes it forward again, at 'speed_mm_s'.
  void retract(double length_mm, double speed_mm_s);
  void unretract(double speed_mm_s);
  bool retracted() const { return retracted_length_mm_ > 0.0; }

  // "G92 E0" in absolute E mode, so E stays small enough for the printer's float arithmetic.
  void reset_e();

  // The position after the last move (assumed for axes never written).
  const Vec3& position() const { return position_; }
  bool position_known() const { return axis_written_[0] && axis_written_[1] && axis_written_[2]; }
  static Vec3 rounded(const Vec3& point);

  const std::vector<GcodeMove>& moves() const { return moves_; }
  std::size_t line_count() const { return line_count_; }

 private:
  // 'given' marks the axes of 'target' the caller asks for; the others stay as they are.
  void write_move(const Vec3& target, const std::array<bool, 3>& given, double filament_mm,
                  double feedrate_mm_s);

  std::ostream& out_;
  bool relative_e_;
  bool text_wanted_ = true;
  Vec3 position_;
  std::array<bool, 3> axis_written_ = {false, false, false};
  double e_exact_ = 0.0;      // the E register, unrounded, since the last reset
  double e_total_mm_ = 0.0;   // filament since the start, of written (rounded) E values
  double feedrate_mm_min_ = -1.0;
  double retracted_length_mm_ = 0.0;
  std::string type_;
  double width_mm_ = 0.0;
  int layer_ = -1;
  std::size_t line_count_ = 0;
  std::vector<GcodeMove> moves_;
};

}  // namespace nps
