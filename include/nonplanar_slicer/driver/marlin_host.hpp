// The Marlin host protocol as a state machine: what to send when, and what the printer's replies mean.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nonplanar_slicer/driver/printer_reply.hpp"

namespace nps::driver {

struct MarlinHostOptions {
  std::size_t lines_in_flight = 4;        // numbered lines sent and not yet acknowledged
  double reply_timeout_s = 5.0;           // silence after which the oldest unacknowledged line is sent again
  double long_command_timeout_s = 900.0;  // the same for G28, G29, M109, M190, M400, G4, M303, M600
  std::size_t max_numbered_length = 96;
};

enum class HostState { Idle, Printing, Paused, Disconnected, Halted, Done, Cancelled, Error };

// "idle", "printing", ... as in PrinterStatus.msg; Disconnected is "connecting" (the port is
// being reopened).
const char* to_string(HostState state);

struct HostEvent {
  enum class Kind { Acknowledged, Temperatures, Warning, Error, Halted, PrinterRestarted, Done };
  Kind kind;
  std::uint32_t job_line = 0;  // Acknowledged: the job line of the command the printer confirmed
  std::string text;            // Acknowledged: the command; Warning/Error: the message; Halted: the
                               // printer's line
};

// Sends a job's lines exactly once and in order however the link misbehaves: each line goes out as
// "N<n> <cmd>*<cs>" after a plain "M110 N0"; the printer refuses any n that is not its last + 1, so
// re-sending is always safe, and the host re-sends from its history whenever it is not sure a line
// arrived. Does no I/O: the caller writes take_output(), feeds each received line to
// on_printer_line() and passes a monotonic time in seconds.
class MarlinHost {
 public:
  explicit MarlinHost(MarlinHostOptions options = {});

  // Starts a new job: numbering restarts with M110 N0; whatever the last job left is dropped.
  void start_job(double now_s);
  // Adds a job line (raw, comments allowed). Returns "" or an error naming 'job_line'; a refused
  // line puts the host in Paused with an Error event (the print cannot continue silently without
  // that line; resume() goes on without it).
  std::string enqueue(std::string_view raw_line, std::uint32_t job_line);
  // No more lines: Done once all are acknowledged.
  void end_of_job();
  // Returns the bytes to write now ("...\n" lines), "" if none.
  std::string take_output(double now_s);
  void on_printer_line(std::string_view line, double now_s);
  void pause();   // nothing is sent until resume()
  void resume();  // after the printer restarted, first renumbers it with M110 N<last acknowledged>
  void cancel();  // the job's unsent lines are dropped
  void emergency_stop();            // "M112\n" first in the next take_output; then Halted
  void on_disconnect(double now_s);  // Disconnected: nothing sent
  void on_reconnect(double now_s);   // sends again from the first unacknowledged line, same numbers

  HostState state() const { return state_; }
  std::size_t queued_lines() const { return unfinished_.size(); }  // enqueued, not yet acknowledged
  // Job lines (blank/comment ones included) fully done.
  std::uint32_t acknowledged_job_lines() const { return acknowledged_job_lines_; }
  const Temperatures& temperatures() const { return temperatures_; }
  std::vector<HostEvent> take_events();

 private:
  struct JobLine {
    std::uint32_t job_line;
    std::uint32_t n;  // 0: blank, comment-only or refused, never sent
    std::string command;
  };
  // One line written and not yet answered: every line the printer reads draws exactly one ok.
  struct Write {
    std::uint64_t serial;
    std::uint32_t n;  // 0: the unnumbered M110
    bool long_running;
    bool first;       // the first time line n is written
  };

  void on_ok(const PrinterReply& reply);
  void on_resend(std::uint32_t wanted);
  void on_start();
  void on_temperatures(const Temperatures& report, double now_s);
  std::optional<Write> forget_oldest_reply();
  void forget_replies_of_executed_lines(std::uint32_t n);
  void confirm_up_to(std::uint32_t n);
  void finish_blank_and_confirmed_lines();
  void check_reply_timeout(std::string& out, double now_s);
  void write_line(std::string& out, const std::string& text, std::uint32_t n, bool long_running,
                  double now_s);
  void write_numbered(std::string& out, std::uint32_t n, double now_s);
  bool long_command_in_flight() const;
  void set_state(HostState state);  // through a disconnection: the state it comes back to
  HostState effective_state() const;
  bool job_active() const;   // a job is printing or paused, all lines enqueued or not
  bool job_running() const;  // ... and more lines may come
  void fail(const std::string& message);  // an Error event and Paused
  void add_event(HostEvent::Kind kind, std::string text, std::uint32_t job_line = 0);

  MarlinHostOptions options_;
  HostState state_ = HostState::Idle;
  HostState state_before_disconnect_ = HostState::Idle;
  std::deque<JobLine> unfinished_;   // enqueued and not fully done, in job order
  std::deque<JobLine> unconfirmed_;  // numbered lines confirmed_ + 1 ...: the history resends use
  std::uint32_t next_number_ = 1;   // the number the next enqueued command gets
  std::uint32_t confirmed_ = 0;     // every line up to this one is executed by the printer
  std::uint32_t highest_sent_ = 0;  // the highest number written so far
  std::uint32_t cursor_ = 1;        // the next number to write
  std::uint32_t acknowledged_job_lines_ = 0;
  bool job_ended_ = false;

  std::optional<std::uint32_t> renumber_to_;  // an M110 N<k> still to be written
  bool renumbering_ = false;                  // an M110 is written and its ok not yet seen
  std::uint32_t renumber_value_ = 0;
  std::uint64_t renumber_serial_ = 0;         // the write of the latest M110
  bool printer_restarted_ = false;
  bool emergency_stop_pending_ = false;

  std::deque<Write> awaiting_reply_;
  std::uint64_t next_serial_ = 0;
  bool resend_requested_ = false;  // the next ok answers a refused line
  bool refused_write_forgotten_ = false;  // ... whose write a timeout gave up on
  bool refused_out_of_order_ = false;     // the printer's error said "Line Number is not Last Line Number+1"
  std::uint64_t timeout_serial_ = 0;  // the first write after the last timeout
  bool replied_since_timeout_ = false;
  double last_progress_s_ = 0;
  bool restart_timer_ = false;

  Temperatures temperatures_;
  std::vector<HostEvent> events_;
};

}  // namespace nps::driver
