// Machine: the command executor of the virtual printer.
#include "virtual_printer/machine.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "virtual_printer/line_checker.hpp"

namespace nps::virtual_printer {

namespace {

constexpr double kTemperatureReportIntervalS = 1.0;  // while M109/M190 wait, as Marlin does
constexpr double kHeatingCheckIntervalS = 0.01;
constexpr double kStepsPerMm[3] = {80.0, 80.0, 400.0};
constexpr char kAxes[4] = {'X', 'Y', 'Z', 'E'};

// Where the parameters start: after the command word.
std::size_t parameters_start(const std::string& command) {
  std::size_t i = command.find_first_not_of(" \t");
  if (i == std::string::npos) return command.size();
  ++i;  // the word's letter
  while (i < command.size() && (std::isdigit(static_cast<unsigned char>(command[i])) || command[i] == '.')) ++i;
  return i;
}

// The number after parameter 'letter' ("X12.5" -> 12.5), if the command has one.
std::optional<double> parameter(const std::string& command, char letter) {
  for (std::size_t i = parameters_start(command); i < command.size(); ++i) {
    if (std::toupper(static_cast<unsigned char>(command[i])) != letter) continue;
    const char* begin = command.c_str() + i + 1;
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    if (end != begin) return value;
  }
  return std::nullopt;
}

bool has_letter(const std::string& command, char letter) {
  for (std::size_t i = parameters_start(command); i < command.size(); ++i) {
    if (std::toupper(static_cast<unsigned char>(command[i])) == letter) return true;
  }
  return false;
}

}  // namespace

Machine::Machine(const MachineOptions& options, double now_s)
    : options_(options),
      hotend_(options.heat_rate_c_per_s),
      bed_(options.heat_rate_c_per_s),
      planner_(options.planner_blocks) {
  hotend_.update(now_s);
  bed_.update(now_s);
}

std::string Machine::start(const std::string& command, double now_s, std::vector<std::string>& out) {
  const std::string word = command_word(command);
  if (word == "G0" || word == "G1" || word == "G2" || word == "G3") move(command, now_s);
  else if (word == "G28" || word == "G29") home(command, now_s);
  else if (word == "G4") after_planner(parameter(command, 'P').value_or(0.0) / 1000.0 + parameter(command, 'S').value_or(0.0), now_s);
  else if (word == "M400") after_planner(0.0, now_s);
  else if (word == "G90") relative_xyz_ = relative_e_ = false;
  else if (word == "G91") relative_xyz_ = relative_e_ = true;
  else if (word == "M82") relative_e_ = false;
  else if (word == "M83") relative_e_ = true;
  else if (word == "G92") set_position(command);
  else if (word == "M104") hotend_.set_target(parameter(command, 'S').value_or(0.0), now_s);
  else if (word == "M140") bed_.set_target(parameter(command, 'S').value_or(0.0), now_s);
  else if (word == "M109") wait_for_temperature(Wait::Kind::HeatHotend, command, now_s);
  else if (word == "M190") wait_for_temperature(Wait::Kind::HeatBed, command, now_s);
  else if (word == "M105") return " " + temperature_report(now_s);
  else if (word == "M114") out.push_back(position_report());
  else if (word == "M155") {
    auto_report_interval_s_ = std::max(0.0, parameter(command, 'S').value_or(0.0));
    next_auto_report_s_ = now_s + auto_report_interval_s_;
  }
  // Everything else (fans, M84, T0, M117 ...) just succeeds.
  return "";
}

void Machine::move(const std::string& command, double now_s) {
  if (const auto feed = parameter(command, 'F'); feed && *feed > 0) feed_rate_mm_s_ = *feed / 60.0;
  double travel[4] = {0, 0, 0, 0};
  for (int axis = 0; axis < 4; ++axis) {
    const auto value = parameter(command, kAxes[axis]);
    if (!value) continue;
    const bool relative = axis == 3 ? relative_e_ : relative_xyz_;
    const double target = relative ? position_[axis] + *value : *value;
    travel[axis] = target - position_[axis];
    position_[axis] = target;
  }
  double length = std::sqrt(travel[0] * travel[0] + travel[1] * travel[1] + travel[2] * travel[2]);
  if (length == 0) length = std::fabs(travel[3]);  // a retraction or prime moves the extruder alone
  const double seconds = length / feed_rate_mm_s_ * options_.time_scale;
  if (seconds <= 0) return;
  planner_.update(now_s);
  if (!planner_.full()) {
    planner_.add(seconds, now_s);
    return;
  }
  Wait wait;
  wait.kind = Wait::Kind::PlannerRoom;
  wait.seconds = seconds;
  wait.next_message_s = now_s + options_.busy_interval_s;
  wait_ = wait;
}

void Machine::after_planner(double seconds, double now_s) {
  planner_.update(now_s);
  if (planner_.empty()) {
    wait_for(seconds, now_s);
    return;
  }
  Wait wait;
  wait.kind = Wait::Kind::PlannerEmpty;
  wait.seconds = seconds;
  wait.next_message_s = now_s + options_.busy_interval_s;
  wait_ = wait;
}

void Machine::keep_alive(Wait& wait, double now_s, std::vector<std::string>& out) {
  if (now_s < wait.next_message_s) return;
  out.push_back("echo:busy: processing");
  wait.next_message_s = now_s + options_.busy_interval_s;
}

void Machine::home(const std::string& command, double now_s) {
  const bool any_axis = has_letter(command, 'X') || has_letter(command, 'Y') || has_letter(command, 'Z');
  for (int axis = 0; axis < 3; ++axis) {
    if (!any_axis || has_letter(command, kAxes[axis])) position_[axis] = 0.0;
  }
  after_planner(options_.home_seconds, now_s);
}

void Machine::set_position(const std::string& command) {
  const bool any_axis = has_letter(command, 'X') || has_letter(command, 'Y') || has_letter(command, 'Z') ||
                        has_letter(command, 'E');
  for (int axis = 0; axis < 4; ++axis) {
    if (!any_axis) position_[axis] = 0.0;
    else if (const auto value = parameter(command, kAxes[axis])) position_[axis] = *value;
  }
}

void Machine::wait_for(double seconds, double now_s) {
  if (seconds <= 0) return;
  Wait wait;
  wait.end_s = now_s + seconds;
  wait.next_message_s = now_s + options_.busy_interval_s;
  wait_ = wait;
}

void Machine::stall(double seconds, double now_s) { wait_for(seconds, now_s); }

void Machine::wait_for_temperature(Wait::Kind kind, const std::string& command, double now_s) {
  Heater& heater = kind == Wait::Kind::HeatHotend ? hotend_ : bed_;
  // S waits only while heating up; R waits for cooling down as well.
  const auto r = parameter(command, 'R');
  heater.set_target(r ? *r : parameter(command, 'S').value_or(heater.target()), now_s);
  Wait wait;
  wait.kind = kind;
  wait.also_when_cooling = r.has_value();
  wait.next_message_s = now_s;  // the first report at once: the host sees the wait begin
  wait_ = wait;
}

void Machine::advance(double now_s, std::vector<std::string>& out) {
  if (!wait_) return;
  Wait& wait = *wait_;
  if (wait.kind == Wait::Kind::Timed) {
    if (now_s >= wait.end_s) {
      wait_.reset();
      return;
    }
    keep_alive(wait, now_s, out);
    return;
  }
  if (wait.kind == Wait::Kind::PlannerRoom || wait.kind == Wait::Kind::PlannerEmpty) {
    planner_.update(now_s);
    if (wait.kind == Wait::Kind::PlannerRoom && !planner_.full()) {
      planner_.add(wait.seconds, now_s);
      wait_.reset();
    } else if (wait.kind == Wait::Kind::PlannerEmpty && planner_.empty()) {
      const double then_s = wait.seconds;
      wait_.reset();
      wait_for(then_s, now_s);
    } else {
      keep_alive(wait, now_s, out);
    }
    return;
  }
  Heater& heater = wait.kind == Wait::Kind::HeatHotend ? hotend_ : bed_;
  heater.update(now_s);
  if (now_s >= wait.next_message_s) {
    out.push_back(temperature_report(now_s));
    wait.next_message_s = now_s + kTemperatureReportIntervalS;
  }
  if (heater.reached(wait.also_when_cooling)) wait_.reset();
}

void Machine::auto_report(double now_s, std::vector<std::string>& out) {
  if (halted_ || auto_report_interval_s_ <= 0 || now_s < next_auto_report_s_) return;
  out.push_back(temperature_report(now_s));
  next_auto_report_s_ = now_s + auto_report_interval_s_;
}

double Machine::next_event_s(double now_s) const {
  double next = std::numeric_limits<double>::infinity();
  if (wait_) {
    next = wait_->next_message_s;
    if (wait_->kind == Wait::Kind::Timed) next = std::min(next, wait_->end_s);
    else if (wait_->kind == Wait::Kind::PlannerRoom || wait_->kind == Wait::Kind::PlannerEmpty)
      next = std::min(next, planner_.next_finish_s());
    // A heater reaches its target between reports: look often enough to answer promptly.
    else next = std::min(next, now_s + kHeatingCheckIntervalS);
  }
  if (!halted_ && auto_report_interval_s_ > 0) next = std::min(next, next_auto_report_s_);
  return next;
}

void Machine::halt() {
  wait_.reset();
  planner_.clear();
  halted_ = true;
}

std::string Machine::temperature_report(double now_s) {
  hotend_.update(now_s);
  bed_.update(now_s);
  char text[128];
  std::snprintf(text, sizeof text, "T:%.1f /%.1f B:%.1f /%.1f @:%d B@:%d", hotend_.temperature(), hotend_.target(),
                bed_.temperature(), bed_.target(), hotend_.power(), bed_.power());
  return text;
}

std::string Machine::position_report() const {
  char text[160];
  std::snprintf(text, sizeof text, "X:%.2f Y:%.2f Z:%.2f E:%.2f Count X:%ld Y:%ld Z:%ld", position_[0], position_[1],
                position_[2], position_[3], std::lround(position_[0] * kStepsPerMm[0]),
                std::lround(position_[1] * kStepsPerMm[1]), std::lround(position_[2] * kStepsPerMm[2]));
  return text;
}

}  // namespace nps::virtual_printer
