// GcodeWriter: G1 lines with only the changing words, E bookkeeping and a record of moves.
#include "nonplanar_slicer/gcode/gcode_writer.hpp"

#include <cmath>
#include <utility>

#include "nonplanar_slicer/config/option_table.hpp"

namespace nps {

namespace {

constexpr int kCoordinateDecimals = 3;
constexpr int kExtrusionDecimals = 5;
const char kAxisLetters[3] = {'X', 'Y', 'Z'};

double round_to(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale;
}

}  // namespace

GcodeWriter::GcodeWriter(std::ostream& out, bool relative_e)
    : out_(out),
      relative_e_(relative_e),
      position_(Vec3::Zero()) {}

void GcodeWriter::assume_position(const Vec3& position) { position_ = rounded(position); }

Vec3 GcodeWriter::rounded(const Vec3& point) {
  return Vec3(round_to(point.x(), kCoordinateDecimals), round_to(point.y(), kCoordinateDecimals),
              round_to(point.z(), kCoordinateDecimals));
}

void GcodeWriter::write_line(const std::string& line) {
  if (text_wanted_) out_ << line << '\n';
  ++line_count_;
}

void GcodeWriter::write_lines(const std::string& text) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    write_line(line);
    start = end + 1;
  }
}

void GcodeWriter::move_to(const Vec3& target, double filament_mm, double feedrate_mm_s) {
  write_move(rounded(target), {true, true, true}, filament_mm, feedrate_mm_s);
}

void GcodeWriter::move_z(double z_mm, double feedrate_mm_s) {
  Vec3 target = position_;
  target.z() = round_to(z_mm, kCoordinateDecimals);
  write_move(target, {false, false, true}, 0.0, feedrate_mm_s);
}

void GcodeWriter::retract(double length_mm, double speed_mm_s) {
  if (length_mm <= 0.0 || retracted()) return;
  write_move(position_, {false, false, false}, -length_mm, speed_mm_s);
  retracted_length_mm_ = length_mm;
}

void GcodeWriter::unretract(double speed_mm_s) {
  if (!retracted()) return;
  write_move(position_, {false, false, false}, retracted_length_mm_, speed_mm_s);
  retracted_length_mm_ = 0.0;
}

void GcodeWriter::reset_e() {
  if (relative_e_) return;
  write_line("G92 E0");
  e_exact_ = 0.0;
}

void GcodeWriter::write_move(const Vec3& target, const std::array<bool, 3>& given,
                             double filament_mm, double feedrate_mm_s) {
  std::string line = "G1";
  bool moves_axis = false;
  for (int axis = 0; axis < 3; ++axis) {
    if (!given[axis]) continue;
    if (!axis_written_[axis] || target[axis] != position_[axis]) {
      if (text_wanted_) {
        line += ' ';
        line += kAxisLetters[axis];
        line += format_number(target[axis], kCoordinateDecimals);
      }
      moves_axis = true;
    }
  }
  // E is rounded as a running total, so rounding errors never add up over a long print.
  const double written_before = round_to(e_exact_, kExtrusionDecimals);
  const double written_after = round_to(e_exact_ + filament_mm, kExtrusionDecimals);
  const double filament_written = written_after - written_before;
  e_exact_ += filament_mm;
  if (filament_written != 0.0 && text_wanted_) {
    line += " E";
    line += format_number(relative_e_ ? filament_written : written_after, kExtrusionDecimals);
  }
  if (!moves_axis && filament_written == 0.0) return;
  const double feedrate_mm_min = std::round(feedrate_mm_s * 60.0);
  if (feedrate_mm_min != feedrate_mm_min_) {
    if (text_wanted_) line += " F" + format_number(feedrate_mm_min, 0);
    feedrate_mm_min_ = feedrate_mm_min;
  }
  write_line(line);

  GcodeMove move;
  move.from = position_;
  for (int axis = 0; axis < 3; ++axis) {
    if (!given[axis]) continue;
    position_[axis] = target[axis];
    axis_written_[axis] = true;
  }
  move.to = position_;
  moves_axis = move.to != move.from;
  move.e_from = e_total_mm_;
  e_total_mm_ += filament_written;
  move.e_to = e_total_mm_;
  move.feedrate_mm_s = feedrate_mm_min / 60.0;
  move.classify(moves_axis);
  move.type = type_;
  move.width_mm = width_mm_;
  move.layer = layer_;
  move.line = static_cast<int>(line_count_);
  moves_.push_back(std::move(move));
}

}  // namespace nps
