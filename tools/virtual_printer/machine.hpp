// Machine: what the printer does with an accepted command (position, heaters, dwell, homing, reports).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "virtual_printer/heater.hpp"

namespace nps::virtual_printer {

struct MachineOptions {
  double heat_rate_c_per_s = 0.0;  // M109/M190 heating speed; 0 = targets are reached at once
  double home_seconds = 0.2;       // how long G28 (and G29) take
  double busy_interval_s = 1.0;    // "echo:busy: processing" period while a long command runs
};

// Moves are instantaneous (the planner is not modelled); G4, G28/G29, M109/M190 and the busy fault
// take time, during which the printer keeps reading (so M112 is still seen) but executes nothing.
class Machine {
 public:
  Machine(const MachineOptions& options, double now_s);

  // Starts 'command' (upper- or lower-case, no line number). Lines it prints before its ok go to
  // 'out'. Returns what its ok line carries after "ok" (M105's temperatures), or "".
  std::string start(const std::string& command, double now_s, std::vector<std::string>& out);
  // Keeps the machine busy for 'seconds', with keep-alives, as if a command took that long.
  void stall(double seconds, double now_s);
  bool running() const { return wait_.has_value(); }
  // Moves a running command on; running() turns false when it is done.
  void advance(double now_s, std::vector<std::string>& out);
  // The M155 temperature auto-report, when one is due.
  void auto_report(double now_s, std::vector<std::string>& out);
  // The earliest time advance() or auto_report() has something to do (infinity if never).
  double next_event_s(double now_s) const;
  // Drops the running command (the emergency stop); nothing is reported any more.
  void halt();

  std::string temperature_report(double now_s);
  std::string position_report() const;

 private:
  struct Wait {
    enum class Kind { Timed, HeatHotend, HeatBed };
    Kind kind = Kind::Timed;
    double end_s = 0.0;           // Timed: when it is over
    double next_message_s = 0.0;  // next keep-alive or temperature report
    bool also_when_cooling = false;
  };

  void move(const std::string& command);
  void home(const std::string& command, double now_s);
  void set_position(const std::string& command);
  void wait_for_temperature(Wait::Kind kind, const std::string& command, double now_s);
  void wait_for(double seconds, double now_s);

  MachineOptions options_;
  Heater hotend_;
  Heater bed_;
  double position_[4] = {0, 0, 0, 0};  // X Y Z E, mm
  bool relative_xyz_ = false;
  bool relative_e_ = false;
  std::optional<Wait> wait_;
  double auto_report_interval_s_ = 0.0;
  double next_auto_report_s_ = 0.0;
  bool halted_ = false;
};

}  // namespace nps::virtual_printer
