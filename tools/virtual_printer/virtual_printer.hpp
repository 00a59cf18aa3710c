// VirtualPrinter: the event loop that feeds MarlinModel from a pseudo-terminal at the wire's pace.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "virtual_printer/byte_pacer.hpp"
#include "virtual_printer/marlin_model.hpp"
#include "virtual_printer/printer_log.hpp"
#include "virtual_printer/printer_options.hpp"
#include "virtual_printer/pty_link.hpp"

namespace nps::virtual_printer {

// One thread does everything: bytes are read from the pty no faster than the baud rate, even
// while a command runs (so the RX ring can overflow as Marlin's does, and M112 is seen at once);
// long commands are waits the loop checks, not sleeps.
class VirtualPrinter {
 public:
  // Opens the log. Throws std::runtime_error naming what could not be opened.
  explicit VirtualPrinter(const PrinterOptions& options);

  // Opens the port, prints "ready PATH" and answers until 'stop_fd' (a signalfd) becomes readable.
  void run(int stop_fd);
  // Removes the link and writes the statistics file.
  void finish();

 private:
  void wait_for_events(int stop_fd, double now_s, bool& stop);
  void read_input(double now_s);
  void send_output();
  void drop_link(double now_s);
  void reconnect_if_due(double now_s);

  PrinterOptions options_;
  double started_s_;
  PtyLink link_;
  BytePacer pacer_;
  PrinterLog log_;
  MarlinModel model_;
  std::optional<double> reconnect_at_s_;
};

}  // namespace nps::virtual_printer
