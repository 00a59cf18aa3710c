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
  std::size_t lines_in_flight = 4;        // numbered lines sent and not yet acknowledged (at most)
  double reply_timeout_s = 5.0;           // silence after which the host asks where the printer is
  double long_command_timeout_s = 900.0;  // the same while G28, G29, M109, M190, M400, G4, M303, M600 run
  std::size_t max_numbered_length = 96;
  std::size_t printer_command_buffer = 4;  // Marlin's BUFSIZE (ADVANCED_OK's B tells the real one)
  std::size_t printer_rx_bytes = 128;      // Marlin's RX_BUFFER_SIZE: unread bytes beyond it are lost
  double link_bytes_per_second = 25000;    // baud / 10: how long bytes on the wire take to arrive
};

enum class HostState { Idle, Printing, Paused, Disconnected, Halted, Done, Cancelled, Error };

// "idle", "printing", ... as in PrinterStatus.msg; Disconnected is "connecting" (the port is
// being reopened).
const char* to_string(HostState state);

struct HostEvent {
  enum class Kind { Acknowledged, Temperatures, Warning, Error, Halted, PrinterRestarted, Done, Info };
  Kind kind;
  std::uint32_t job_line = 0;  // Acknowledged: the job line of the command the printer confirmed
  std::string text;            // Acknowledged: the command; Warning/Error/Info: the message; Halted:
                               // the printer's line
};

// What M115 said about the firmware.
struct PrinterCapabilities {
  bool answered = false;  // M115 was answered (with its ok)
  std::string firmware_name;
  std::optional<bool> advanced_ok;
  std::optional<bool> emergency_parser;
};

// Sends a job's lines exactly once and in order to a printer that buffers like Marlin: each line
// goes out as "N<n> <cmd>*<cs>" after "M110 N0"; the printer refuses any n that is not its last + 1,
// so sending a line again is always safe. Oks are accounted exactly (see marlin_host.cpp); at most
// min(lines_in_flight, BUFSIZE) lines are unacknowledged and never more unread bytes than the
// printer's RX ring holds. Does no I/O: the caller writes take_output(), feeds each received line to
// on_printer_line() and passes a monotonic time in seconds.
class MarlinHost {
 public:
  explicit MarlinHost(MarlinHostOptions options = {});

  // The port is open (the first time): asks M115 what the firmware can do.
  void on_connect(double now_s);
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
  void pause();           // nothing is sent until resume()
  void resume();          // after the printer restarted, first renumbers it with M110 N<last acknowledged>
  void cancel();          // the job's unsent lines are dropped
  void emergency_stop();  // "M112\n" first in the next take_output; then Halted
  void on_disconnect(double now_s);  // Disconnected: nothing sent
  void on_reconnect(double now_s);   // asks M115 again, then goes on from the first line not taken

  HostState state() const { return state_; }
  std::size_t queued_lines() const { return unfinished_.size(); }  // enqueued, not yet acknowledged
  // Job lines (blank/comment ones included) fully done.
  std::uint32_t acknowledged_job_lines() const { return acknowledged_job_lines_; }
  const Temperatures& temperatures() const { return temperatures_; }
  const PrinterCapabilities& capabilities() const { return capabilities_; }
  std::vector<HostEvent> take_events();

 private:
  struct JobLine {
    std::uint32_t job_line;
    std::uint32_t n;  // 0: blank, comment-only or refused, never sent
    std::string command;
    std::size_t bytes = 0;  // on the wire: "N<n> <command>*<cs>\n"
    bool long_running = false;
    bool reports_temperatures = false;  // an M105: its ok looks like a poll's
  };
  // An unnumbered command of the host's own. Sync, Capabilities and Renumber are written alone
  // (nothing numbered goes out until their answer); Poll goes out between numbered lines.
  enum class Control { Sync, Capabilities, Renumber, Poll };
  struct ControlWrite {
    Control kind;
    std::uint64_t epoch;
    std::uint32_t accepted_before;  // Poll/Sync: lines proven taken when it was written
    std::uint32_t written_before;   // Poll: the highest line written since the last rewind
    bool trusted;                   // Poll: no resend request since it was written
    std::size_t bytes;
  };

  void on_ok(const PrinterReply& reply, bool has_temperatures);
  void on_control_answered(const ControlWrite& control);
  void on_resend(std::uint32_t wanted, double now_s);
  void on_start();
  void on_capability_line(const PrinterReply& reply);
  void on_temperatures(const Temperatures& report, double now_s);
  void confirm_up_to(std::uint32_t n);
  void finish_blank_and_confirmed_lines();
  void check_reply_timeout(std::string& out, double now_s);
  void write_controls(std::string& out, double now_s);
  void write_poll(std::string& out, bool trusted);
  void write_control(std::string& out, Control kind, const std::string& text, bool trusted);
  void write_numbered(std::string& out, std::uint32_t n);
  void write_lines(std::string& out, double now_s);
  std::size_t window() const;
  std::size_t numbered_in_flight() const;
  std::size_t unread_bytes() const;  // bytes written that may still sit in the printer's RX ring
  std::size_t wire_bytes(std::uint32_t n) const;
  bool exclusive_control_outstanding() const;      // M115 or M110 awaits its ok
  bool control_written_alone_outstanding() const;  // ... or a Sync its "ok T:"
  bool job_m105_in_flight() const;
  bool long_command_in_flight() const;
  bool advanced_ok() const;
  void set_state(HostState state);  // through a disconnection: the state it comes back to
  HostState effective_state() const;
  bool job_active() const;                // a job is printing or paused, all lines enqueued or not
  bool job_running() const;               // ... and more lines may come
  void fail(const std::string& message);  // an Error event and Paused
  void add_event(HostEvent::Kind kind, std::string text, std::uint32_t job_line = 0);

  MarlinHostOptions options_;
  HostState state_ = HostState::Idle;
  HostState state_before_disconnect_ = HostState::Idle;
  std::deque<JobLine> unfinished_;   // enqueued and not fully done, in job order
  std::deque<JobLine> unconfirmed_;  // numbered lines confirmed_ + 1 ...: the history resends use
  std::uint32_t next_number_ = 1;    // the number the next enqueued command gets
  std::uint32_t confirmed_ = 0;      // every line up to this one is executed by the printer
  std::uint32_t accepted_ = 0;       // every line up to this one is in the printer's queue or done
  std::uint32_t highest_sent_ = 0;   // the highest number written so far
  std::uint32_t cursor_ = 1;         // the next number to write
  std::uint32_t acknowledged_job_lines_ = 0;
  bool job_ended_ = false;
  std::uint64_t epoch_ = 0;       // one per job: a control of an older job confirms nothing
  bool numbering_ready_ = false;  // this job's M110 N0 is answered: plain oks are its lines'
  std::uint32_t renumber_value_ = 0;
  bool printer_restarted_ = false;
  bool emergency_stop_pending_ = false;

  std::deque<Control> pending_controls_;  // exclusive controls still to write, in order
  std::deque<ControlWrite> controls_;     // controls written and not yet answered, in order
  bool quiet_ = true;                     // no numbered line was written since the last Sync answer
  std::size_t refusal_oks_due_ = 0;       // oks that answer refused lines (one follows each resend)
  std::optional<double> settle_until_s_;  // after a resend request: no writes until the wire is quiet
  double last_reply_s_ = 0;
  double last_poll_s_ = 0;
  bool restart_timer_ = false;
  std::size_t printer_buffer_ = 0;  // BUFSIZE as ADVANCED_OK's B showed it (0: not seen)
  bool advanced_ok_seen_ = false;
  bool capabilities_reported_ = false;

  PrinterCapabilities capabilities_;
  Temperatures temperatures_;
  std::vector<HostEvent> events_;
};

}  // namespace nps::driver
