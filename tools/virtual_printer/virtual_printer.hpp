// VirtualPrinter: the event loop that reads the port at the baud rate and answers like Marlin.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "virtual_printer/byte_pacer.hpp"
#include "virtual_printer/fault_injector.hpp"
#include "virtual_printer/line_checker.hpp"
#include "virtual_printer/machine.hpp"
#include "virtual_printer/printer_log.hpp"
#include "virtual_printer/printer_options.hpp"
#include "virtual_printer/printer_statistics.hpp"
#include "virtual_printer/pty_link.hpp"
#include "virtual_printer/serial_lines.hpp"

namespace nps::virtual_printer {

// One thread does everything: it reads whenever the pacer allows, even while a command runs,
// so the emergency parser sees M112 at once; long commands are waits the loop checks, not sleeps.
class VirtualPrinter {
 public:
  // Opens the log. Throws std::runtime_error naming what could not be opened.
  explicit VirtualPrinter(const PrinterOptions& options);

  // Opens the port, prints "ready PATH" and answers until 'stop_fd' (a signalfd) becomes readable.
  void run(int stop_fd);
  // Removes the link and writes the statistics file.
  void finish();

 private:
  // A line accepted for execution, from its (optional) busy stall to its ok.
  struct RunningLine {
    CheckedLine line;
    bool stalling = false;  // the busy fault runs first
    bool lose_ok = false;
    std::string ok_extra;   // what the ok carries (M105's temperatures)
  };

  void wait_for_events(int stop_fd, double now_s, bool& stop);
  void read_input(double now_s);
  void receive_line(std::string line);
  void execute(double now_s);
  void process(const std::string& raw, double now_s);
  void begin_current(double now_s);
  void finish_current(double now_s);
  void refuse(const std::string& error);
  void emergency_stop();
  void drop_link(double now_s);
  void reconnect_if_due(double now_s);
  void send_ok(const std::string& extra);
  void send(const std::string& line);
  void send_all(std::vector<std::string>& lines);

  PrinterOptions options_;
  double started_s_;
  PtyLink link_;
  BytePacer pacer_;
  LineSplitter splitter_;
  LineChecker checker_;
  FaultInjector faults_;
  Machine machine_;
  PrinterLog log_;
  PrinterStatistics statistics_;
  std::deque<std::string> received_;  // read, not yet executed (Marlin's command buffer)
  std::optional<RunningLine> current_;
  std::uint64_t numbered_lines_executed_ = 0;  // the position of a line for the fault injector
  bool greeted_ = false;
  bool halted_ = false;
  bool disconnected_once_ = false;
  std::optional<double> reconnect_at_s_;
};

}  // namespace nps::virtual_printer
