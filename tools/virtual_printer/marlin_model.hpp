// MarlinModel: Marlin's serial input, command queue and answers, driven by the bytes that arrive and the clock.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "virtual_printer/fault_injector.hpp"
#include "virtual_printer/line_checker.hpp"
#include "virtual_printer/machine.hpp"
#include "virtual_printer/printer_statistics.hpp"
#include "virtual_printer/serial_lines.hpp"

namespace nps::virtual_printer {

struct MarlinModelOptions {
  std::size_t rx_buffer_bytes = 128;  // RX_BUFFER_SIZE
  std::size_t command_buffer = 4;     // BUFSIZE: queued commands, the one executing included
  bool advanced_ok = false;           // "ok N<n> P<planner free> B<queue free>" instead of "ok"
  FaultOptions faults;
  double busy_seconds = 3.0;     // length of an injected busy period
  double command_seconds = 0.0;  // the firmware's own time per command before its ok (parsing,
                                 // planning: about a millisecond for a move on an 8-bit board)
  MachineOptions machine;
  std::optional<std::uint32_t> disconnect_at_line;  // the link drops as this line finishes (once)
};

// The printer as Marlin's queue.cpp and serial code make it behave (no I/O, no clock of its own):
// - receive() puts bytes into the RX ring as they come off the wire; bytes that do not fit are lost;
// - a complete line leaves the ring only while the command queue has room, and only between
//   commands (a command that waits, such as M109 or a move with the planner full, blocks reading);
// - a line with a bad checksum or number is answered at once with Error, Resend and ok, and the ring
//   is flushed: lines behind it get no answer; lines before it still wait for their oks;
// - a command's ok comes when it has been executed (a move: handed to the planner);
// - M112 acts as its bytes arrive (the emergency parser), ahead of everything queued.
// Faults (garbled lines, lost oks, busy periods) are decided per accepted numbered line.
class MarlinModel {
 public:
  // 'executed' is told every command as it starts executing (M112 included).
  MarlinModel(const MarlinModelOptions& options, double now_s, std::function<void(const std::string&)> executed);

  // Bytes arriving from the wire at 'now_s' (the caller paces them at the link's rate).
  void receive(std::string_view bytes, double now_s);
  // Moves the queue, the planner and the heaters on to 'now_s'.
  void advance(double now_s);
  // Lines the printer sent since the last call, without terminators.
  std::vector<std::string> take_output();
  // The earliest time advance() has something to do (infinity if nothing until more bytes come).
  double next_event_s(double now_s) const;
  // The link dropped: what the printer sends is lost until it is back, and a line cut short in the
  // ring is dropped; the queue goes on executing.
  void on_link_lost();
  void on_link_back() { link_up_ = true; }
  // True once, when the line of 'disconnect_at_line' has finished: the caller drops the link.
  bool take_disconnect_request();

  bool halted() const { return halted_; }
  const PrinterStatistics& statistics() const { return statistics_; }

 private:
  struct QueuedLine {
    CheckedLine line;
    std::uint64_t position = 0;  // accepted numbered lines before it, for the fault injector
    bool fault_applies = false;
    bool lose_ok = false;
  };

  void fetch_lines(double now_s);
  void read_line(const std::string& raw, double now_s);
  bool start_front(double now_s);  // false while it runs
  void finish_front();
  void refuse(const std::string& error);
  void emergency_stop();
  void send_ok(const std::string& extra, std::optional<std::int64_t> number);
  void send(std::string line);
  void send_firmware_info();

  MarlinModelOptions options_;
  std::function<void(const std::string&)> executed_;
  ReceiveRing ring_;
  std::string wire_line_;  // the emergency parser's view of the line arriving
  LineChecker checker_;
  FaultInjector faults_;
  Machine machine_;
  PrinterStatistics statistics_;
  std::deque<QueuedLine> queue_;  // front: the command executing, once 'running_'
  bool running_ = false;
  bool stalling_ = false;         // the front's injected busy period runs first
  std::string ok_extra_;          // what the front's ok carries (M105's temperatures)
  std::uint64_t accepted_numbered_ = 0;
  std::vector<std::string> output_;
  bool greeted_ = false;
  bool halted_ = false;
  bool link_up_ = true;
  bool disconnected_once_ = false;
  bool disconnect_requested_ = false;
};

}  // namespace nps::virtual_printer
