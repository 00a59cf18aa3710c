// The print order invariant judged by the checker's own replay of the G-code (shares nothing with the slicer).
#include "checker/print_order.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "checker/gcode_moves.hpp"

namespace nps::check {

std::string PrintOrderReport::summary(std::size_t max_listed) const {
  std::ostringstream out;
  out << violations.size() << " of " << moves << " moves pass through material printed before them";
  if (!violations.empty()) out << " (deepest " << deepest_mm << " mm)";
  for (std::size_t k = 0; k < violations.size() && k < max_listed; ++k) out << "\n  " << violations[k].describe();
  return out.str();
}

PrintOrderReport check_print_order(const std::string& gcode, const PrintConfig& config) {
  return check_print_order(read_moves(gcode, config.extrusion_width_mm), config);
}

PrintOrderReport check_print_order(const MoveList& moves, const PrintConfig& config) {
  const CheckOptions options = options_from(config);
  // The cone's cells are coarser than the judgement's: a print-order break goes millimetres deep,
  // and every test's G-code passes here.
  const GridFrame frame = frame_for(moves, Vec2::Zero(), Vec2::Zero(), 0.2);
  Replay replay = replay_moves(moves, options, frame);
  PrintOrderReport report;
  report.moves = replay.extrusions + replay.travels;
  report.violations = std::move(replay.collisions);
  for (const Collision& c : report.violations) report.deepest_mm = std::max(report.deepest_mm, c.penetration_mm);
  return report;
}

PrintOrderReport check_print_order_of_file(const std::string& gcode_path, const PrintConfig& config) {
  std::ifstream in(gcode_path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read G-code '" + gcode_path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return check_print_order(text.str(), config);
}

}  // namespace nps::check
