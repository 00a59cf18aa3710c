// Machine: what the printer does with an accepted command (position, heaters, dwell, homing, reports).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "virtual_printer/heater.hpp"
#include "virtual_printer/motion_planner.hpp"

namespace nps::virtual_printer {

struct MachineOptions {
  double heat_rate_c_per_s = 0.0;  // M109/M190 heating speed; 0 = targets are reached at once
  double home_seconds = 0.2;       // how long G28 (and G29) take
  double busy_interval_s = 1.0;    // "echo:busy: processing" period while a long command runs
  double time_scale = 1.0;         // a move takes length / feed rate x this (1: real time, 0: at once)
  std::size_t planner_blocks = 16;  // Marlin's BLOCK_BUFFER_SIZE
};

// A move is done once the planner takes it; with the planner full it waits (sending busy keep-alives)
// for the head to finish a block. G4, G28/G29 and M400 first wait for the planner to empty; M109/M190
// wait for their heater. While a command waits, the printer executes nothing else.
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

  std::size_t planner_free_blocks() const { return planner_.free_blocks(); }
  std::string temperature_report(double now_s);
  std::string position_report() const;

 private:
  struct Wait {
    enum class Kind { Timed, HeatHotend, HeatBed, PlannerRoom, PlannerEmpty };
    Kind kind = Kind::Timed;
    double end_s = 0.0;           // Timed: when it is over
    double seconds = 0.0;         // PlannerRoom: the move to plan; PlannerEmpty: the wait that follows
    double next_message_s = 0.0;  // next keep-alive or temperature report
    bool also_when_cooling = false;
  };

  void move(const std::string& command, double now_s);
  void after_planner(double seconds, double now_s);
  void keep_alive(Wait& wait, double now_s, std::vector<std::string>& out);
  void home(const std::string& command, double now_s);
  void set_position(const std::string& command);
  void wait_for_temperature(Wait::Kind kind, const std::string& command, double now_s);
  void wait_for(double seconds, double now_s);

  MachineOptions options_;
  Heater hotend_;
  Heater bed_;
  MotionPlanner planner_;
  double position_[4] = {0, 0, 0, 0};  // X Y Z E, mm
  double feed_rate_mm_s_ = 25.0;       // Marlin starts at 1500 mm/min
  bool relative_xyz_ = false;
  bool relative_e_ = false;
  std::optional<Wait> wait_;
  double auto_report_interval_s_ = 0.0;
  double next_auto_report_s_ = 0.0;
  bool halted_ = false;
};

}  // namespace nps::virtual_printer
