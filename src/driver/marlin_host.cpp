// MarlinHost: line numbering, the window of lines in flight, resends, timeouts, pause and emergency stop.
//
// What the host knows for sure about the printer, and why:
// - "Resend: m" says the printer executed every line up to m - 1 and nothing after.
// - ADVANCED_OK's "ok N<n>" says it executed every line up to n.
// - A plain ok that does not follow a resend request answers a line the printer executed; since it
//   executes only n == last + 1, at least the oldest unconfirmed line is done, so each such ok
//   confirms one more line. A lost ok makes the host count too few, never too many: it sends again,
//   and the printer refuses what it already has. Counting too many would lose a line.
#include "nonplanar_slicer/driver/marlin_host.hpp"

#include <algorithm>
#include <cstdio>

#include "nonplanar_slicer/driver/gcode_line.hpp"

namespace nps::driver {

namespace {

bool is_renumbering_command(const std::string& command) {
  return (command.rfind("M110", 0) == 0 || command.rfind("m110", 0) == 0) &&
         (command.size() == 4 || command[4] == ' ');
}

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", seconds);
  return text;
}

}  // namespace

const char* to_string(HostState state) {
  switch (state) {
    case HostState::Idle: return "idle";
    case HostState::Printing: return "printing";
    case HostState::Paused: return "paused";
    case HostState::Disconnected: return "connecting";
    case HostState::Halted: return "halted";
    case HostState::Done: return "done";
    case HostState::Cancelled: return "cancelled";
    case HostState::Error: return "error";
  }
  return "error";
}

MarlinHost::MarlinHost(MarlinHostOptions options) : options_(options) {
  options_.lines_in_flight = std::max<std::size_t>(1, options_.lines_in_flight);
}

void MarlinHost::start_job(double now_s) {
  // Writes of an earlier job stay in awaiting_reply_: their oks still arrive and must not be
  // taken for this job's.
  unfinished_.clear();
  unconfirmed_.clear();
  next_number_ = 1;
  confirmed_ = 0;
  highest_sent_ = 0;
  cursor_ = 1;
  acknowledged_job_lines_ = 0;
  job_ended_ = false;
  renumber_to_ = 0;
  renumber_value_ = 0;
  renumbering_ = false;
  printer_restarted_ = false;
  emergency_stop_pending_ = false;
  resend_requested_ = false;
  last_progress_s_ = now_s;
  set_state(HostState::Printing);
}

std::string MarlinHost::enqueue(std::string_view raw_line, std::uint32_t job_line) {
  const std::string where = "job line " + std::to_string(job_line) + ": ";
  if (!job_running()) {
    return where + "no job is running (call start_job first; the job may be " +
           to_string(effective_state()) + ")";
  }
  std::string command = strip_gcode_comment(raw_line);
  std::string problem;
  if (!command.empty()) {
    problem = is_renumbering_command(command)
                  ? "M110 would renumber the printer's lines; the host numbers them itself"
                  : check_host_command(command, options_.max_numbered_length, next_number_);
  }
  if (command.empty() || !problem.empty()) {
    unfinished_.push_back({job_line, 0, ""});
    if (!problem.empty()) fail(where + problem);
    finish_blank_and_confirmed_lines();
    return problem.empty() ? "" : where + problem;
  }
  const JobLine line{job_line, next_number_++, std::move(command)};
  unfinished_.push_back(line);
  unconfirmed_.push_back(line);
  return "";
}

void MarlinHost::end_of_job() {
  if (!job_running()) return;
  job_ended_ = true;
  finish_blank_and_confirmed_lines();
}

std::string MarlinHost::take_output(double now_s) {
  std::string out;
  if (state_ == HostState::Disconnected) return out;
  if (emergency_stop_pending_) {
    emergency_stop_pending_ = false;
    return "M112\n";
  }
  if (restart_timer_) {
    last_progress_s_ = now_s;
    restart_timer_ = false;
  }
  if (state_ != HostState::Printing) return out;
  check_reply_timeout(out, now_s);
  if (renumber_to_) {
    renumber_value_ = *renumber_to_;
    renumber_to_.reset();
    renumbering_ = true;
    renumber_serial_ = next_serial_;
    write_line(out, "M110 N" + std::to_string(renumber_value_), 0, false, now_s);
  }
  if (renumbering_) return out;  // numbered lines wait for the M110's ok
  while (awaiting_reply_.size() < options_.lines_in_flight && cursor_ < next_number_) {
    write_numbered(out, cursor_, now_s);
    ++cursor_;
  }
  return out;
}

void MarlinHost::on_printer_line(std::string_view line, double now_s) {
  const PrinterReply reply = parse_printer_reply(line);
  if (reply.temperatures) on_temperatures(*reply.temperatures, now_s);
  if (reply.halted) {
    set_state(HostState::Halted);
    unfinished_.clear();
    unconfirmed_.clear();
    awaiting_reply_.clear();
    add_event(HostEvent::Kind::Halted, std::string(line));  // the printer's own words
    return;
  }
  if (effective_state() == HostState::Halted) return;
  if (reply.start) {
    on_start();
    return;
  }
  if (reply.busy) last_progress_s_ = now_s;
  if (reply.error && reply.error->find("Last Line") != std::string::npos) {
    // A refusal starts while the last one still waits for its ok: that ok was lost.
    if (resend_requested_ && !refused_write_forgotten_) forget_oldest_reply();
    resend_requested_ = false;
    refused_out_of_order_ = reply.error->find("Line Number is not") != std::string::npos;
  }
  if (reply.error) {
    const bool garbled = reply.error->find("checksum") != std::string::npos ||
                         reply.error->find("Checksum") != std::string::npos;
    const bool transmission = reply.error->find("Last Line") != std::string::npos;
    if (garbled) add_event(HostEvent::Kind::Warning, "printer: " + *reply.error + " (sending again)");
    if (!transmission) add_event(HostEvent::Kind::Error, "printer: " + *reply.error);
  }
  if (reply.echo && reply.echo->rfind("Unknown command", 0) == 0) {
    add_event(HostEvent::Kind::Warning, "printer: " + *reply.echo);
  }
  if (reply.resend_line || reply.ok) replied_since_timeout_ = true;
  if (reply.resend_line) {
    last_progress_s_ = now_s;
    on_resend(*reply.resend_line);
  }
  if (reply.ok) {
    last_progress_s_ = now_s;
    on_ok(reply);
  }
}

void MarlinHost::on_ok(const PrinterReply& reply) {
  const bool answers_refused_line = resend_requested_;
  resend_requested_ = false;
  // A timeout may have given up on the refused write already; and an executed line's ADVANCED_OK
  // does not answer the first write of a later line (that write's reply is still to come).
  const bool answers_nothing_awaited =
      (answers_refused_line && refused_write_forgotten_) ||
      (!answers_refused_line && reply.ok_line && !awaiting_reply_.empty() && awaiting_reply_.front().first &&
       awaiting_reply_.front().n > *reply.ok_line);
  const std::optional<Write> answered = answers_nothing_awaited ? std::nullopt : forget_oldest_reply();
  if (renumbering_) {
    if (answered && answered->serial >= renumber_serial_) {
      renumbering_ = false;
      cursor_ = confirmed_ + 1;
    }
    return;
  }
  if (answers_refused_line || !job_active()) return;
  if (reply.ok_line) {
    forget_replies_of_executed_lines(*reply.ok_line);
    confirm_up_to(std::min(*reply.ok_line, highest_sent_));
  } else if (confirmed_ < highest_sent_) {
    confirm_up_to(confirmed_ + 1);
  }
}

std::optional<MarlinHost::Write> MarlinHost::forget_oldest_reply() {
  if (awaiting_reply_.empty()) return std::nullopt;
  const Write oldest = awaiting_reply_.front();
  awaiting_reply_.pop_front();
  return oldest;
}

// Once the printer says it executed every line up to 'n', the replies to the first writes of those
// lines have come or were lost: they can no longer be awaited. (A line written again may still
// draw a refusal, so those writes stay.)
void MarlinHost::forget_replies_of_executed_lines(std::uint32_t n) {
  awaiting_reply_.erase(std::remove_if(awaiting_reply_.begin(), awaiting_reply_.end(),
                                       [n](const Write& write) { return write.first && write.n != 0 && write.n <= n; }),
                        awaiting_reply_.end());
}

void MarlinHost::on_resend(std::uint32_t wanted) {
  if (resend_requested_ && !refused_write_forgotten_) forget_oldest_reply();  // the last refusal's ok was lost
  resend_requested_ = true;
  refused_write_forgotten_ = false;
  const bool out_of_order = refused_out_of_order_;
  refused_out_of_order_ = false;
  // While renumbering, the request is about a line written before the M110.
  if (renumbering_ || wanted == 0 || !job_active()) return;
  const std::uint32_t executed = wanted - 1;
  if (executed > highest_sent_) {
    fail("the printer asks for line " + std::to_string(wanted) + " but the host sent lines up to " +
         std::to_string(highest_sent_) + " only: the printer's line numbers do not follow this job's");
    return;
  }
  if (executed < confirmed_) {
    fail("the printer asks for line " + std::to_string(wanted) + " although it confirmed lines up to " +
         std::to_string(confirmed_) + ": it lost lines it had executed; the print cannot continue here");
    return;
  }
  confirm_up_to(executed);
  forget_replies_of_executed_lines(executed);
  if (cursor_ == wanted) return;  // already the next line to write
  // The request answers the oldest write awaiting a reply. If 'wanted' was written after it, the
  // printer reads it soon: after one garbled line every line in flight behind it draws the same
  // request, and rewinding for each would send the same lines again and again.
  // When the printer says the refused line was out of order, the refused write did not carry
  // 'wanted', so any write of it still awaited is on its way.
  const auto first_after_refused = awaiting_reply_.begin() + (awaiting_reply_.empty() || out_of_order ? 0 : 1);
  const bool wanted_on_its_way = std::any_of(first_after_refused, awaiting_reply_.end(),
                                             [wanted](const Write& write) { return write.n == wanted; });
  if (!wanted_on_its_way) cursor_ = wanted;
}

void MarlinHost::on_start() {
  // A printer that starts up before the job's numbered lines go out loses nothing.
  if (highest_sent_ == 0 || !job_active()) return;
  printer_restarted_ = true;
  awaiting_reply_.clear();
  resend_requested_ = false;
  renumbering_ = false;
  set_state(HostState::Paused);
  add_event(HostEvent::Kind::PrinterRestarted,
            "the printer restarted (it sent 'start') with line " + std::to_string(confirmed_ + 1) +
                " of the job unconfirmed: it lost its position and heaters, so the print is paused");
}

void MarlinHost::on_temperatures(const Temperatures& report, double now_s) {
  temperatures_.hotend = report.hotend;
  if (report.has_hotend_target) {
    temperatures_.hotend_target = report.hotend_target;
    temperatures_.has_hotend_target = true;
  }
  if (report.has_bed) {
    temperatures_.bed = report.bed;
    temperatures_.has_bed = true;
  }
  if (report.has_bed_target) {
    temperatures_.bed_target = report.bed_target;
    temperatures_.has_bed_target = true;
  }
  // While M109 or M190 waits, the reports are Marlin's sign of life.
  if (long_command_in_flight()) last_progress_s_ = now_s;
  add_event(HostEvent::Kind::Temperatures, "");
}

void MarlinHost::confirm_up_to(std::uint32_t n) {
  if (n <= confirmed_) return;
  while (!unconfirmed_.empty() && unconfirmed_.front().n <= n) unconfirmed_.pop_front();
  confirmed_ = n;
  cursor_ = std::max(cursor_, n + 1);
  finish_blank_and_confirmed_lines();
}

void MarlinHost::finish_blank_and_confirmed_lines() {
  while (!unfinished_.empty() && unfinished_.front().n <= confirmed_) {
    JobLine& line = unfinished_.front();
    if (line.n != 0) add_event(HostEvent::Kind::Acknowledged, std::move(line.command), line.job_line);
    ++acknowledged_job_lines_;
    unfinished_.pop_front();
  }
  if (job_ended_ && unfinished_.empty() && state_ == HostState::Printing && !renumbering_) {
    state_ = HostState::Done;
    add_event(HostEvent::Kind::Done, "all " + std::to_string(acknowledged_job_lines_) +
                                         " job lines are acknowledged");
  }
}

void MarlinHost::check_reply_timeout(std::string& out, double now_s) {
  const bool waiting = !awaiting_reply_.empty() || renumbering_ || confirmed_ < highest_sent_;
  if (!waiting) return;
  const double limit = long_command_in_flight() ? options_.long_command_timeout_s : options_.reply_timeout_s;
  if (now_s - last_progress_s_ < limit) return;
  // The printer may only be slow, so the writes awaiting a reply stay: should their oks come late,
  // they must not be taken for newer lines'. Those written before an earlier timeout with no reply
  // at all since then are lost. (The resend-request mark stays too: the ok it waits for must not
  // confirm anything.)
  if (!replied_since_timeout_) {
    refused_write_forgotten_ = resend_requested_;
    const std::uint64_t lost_before = timeout_serial_;
    awaiting_reply_.erase(std::remove_if(awaiting_reply_.begin(), awaiting_reply_.end(),
                                         [lost_before](const Write& write) { return write.serial < lost_before; }),
                          awaiting_reply_.end());
  }
  timeout_serial_ = next_serial_;
  replied_since_timeout_ = false;
  last_progress_s_ = now_s;
  if (renumbering_) {
    // Any M110's ok will do now; older writes could keep the count behind for ever.
    awaiting_reply_.clear();
    renumbering_ = false;
    renumber_to_ = renumber_value_;
    add_event(HostEvent::Kind::Warning, "no reply from the printer for " + seconds_text(limit) +
                                            " s: sending M110 N" + std::to_string(renumber_value_) + " again");
    return;
  }
  if (confirmed_ >= highest_sent_) {
    awaiting_reply_.clear();  // every line is confirmed: what is awaited are lost oks
    return;
  }
  add_event(HostEvent::Kind::Warning, "no reply from the printer for " + seconds_text(limit) +
                                          " s: sending line " + std::to_string(confirmed_ + 1) + " again");
  // The printer refuses the line if it has it, and its resend request then says where it is (and
  // so which oks were lost). This one line may go beyond the window.
  if (cursor_ > confirmed_ + 1) write_numbered(out, confirmed_ + 1, now_s);
}

void MarlinHost::write_line(std::string& out, const std::string& text, std::uint32_t n, bool long_running,
                            double now_s) {
  out += text;
  out += '\n';
  awaiting_reply_.push_back({next_serial_++, n, long_running, n > highest_sent_});
  last_progress_s_ = now_s;
}

void MarlinHost::write_numbered(std::string& out, std::uint32_t n, double now_s) {
  const JobLine& line = unconfirmed_.at(n - confirmed_ - 1);
  write_line(out, numbered_gcode_line(n, line.command), n, is_long_running_command(line.command), now_s);
  highest_sent_ = std::max(highest_sent_, n);
}

bool MarlinHost::long_command_in_flight() const {
  const bool oldest_is_long = !unconfirmed_.empty() && unconfirmed_.front().n <= highest_sent_ &&
                              is_long_running_command(unconfirmed_.front().command);
  return oldest_is_long || std::any_of(awaiting_reply_.begin(), awaiting_reply_.end(),
                                       [](const Write& write) { return write.long_running; });
}

void MarlinHost::pause() {
  if (effective_state() == HostState::Printing) set_state(HostState::Paused);
}

void MarlinHost::resume() {
  if (effective_state() != HostState::Paused) return;
  set_state(HostState::Printing);
  restart_timer_ = true;
  if (printer_restarted_) {
    // The user chose to go on: tell the printer which line it is at, then continue from there.
    printer_restarted_ = false;
    renumber_to_ = confirmed_;
    cursor_ = confirmed_ + 1;
  }
  finish_blank_and_confirmed_lines();
}

void MarlinHost::cancel() {
  if (!job_active()) return;
  unfinished_.clear();
  unconfirmed_.clear();
  renumber_to_.reset();
  renumbering_ = false;
  job_ended_ = true;
  set_state(HostState::Cancelled);
}

void MarlinHost::emergency_stop() {
  emergency_stop_pending_ = true;
  unfinished_.clear();
  unconfirmed_.clear();
  renumber_to_.reset();
  renumbering_ = false;
  job_ended_ = true;
  set_state(HostState::Halted);
}

void MarlinHost::on_disconnect(double now_s) {
  if (state_ == HostState::Disconnected) return;
  state_before_disconnect_ = state_;
  state_ = HostState::Disconnected;
  // Replies to what was written cannot come any more.
  awaiting_reply_.clear();
  resend_requested_ = false;
  last_progress_s_ = now_s;
}

void MarlinHost::on_reconnect(double now_s) {
  if (state_ != HostState::Disconnected) return;
  state_ = state_before_disconnect_;
  // The printer may have executed some of the lines in flight: it refuses those, and its resend
  // request says where to go on.
  cursor_ = confirmed_ + 1;
  if (renumbering_) {
    renumbering_ = false;
    renumber_to_ = renumber_value_;
  }
  last_progress_s_ = now_s;
}

std::vector<HostEvent> MarlinHost::take_events() {
  std::vector<HostEvent> events;
  events.swap(events_);
  return events;
}

void MarlinHost::set_state(HostState state) {
  if (state_ == HostState::Disconnected) {
    state_before_disconnect_ = state;
  } else {
    state_ = state;
  }
}

HostState MarlinHost::effective_state() const {
  return state_ == HostState::Disconnected ? state_before_disconnect_ : state_;
}

bool MarlinHost::job_active() const {
  const HostState state = effective_state();
  return state == HostState::Printing || state == HostState::Paused;
}

bool MarlinHost::job_running() const { return job_active() && !job_ended_; }

void MarlinHost::fail(const std::string& message) {
  add_event(HostEvent::Kind::Error, message);
  if (effective_state() == HostState::Printing) set_state(HostState::Paused);
}

void MarlinHost::add_event(HostEvent::Kind kind, std::string text, std::uint32_t job_line) {
  events_.push_back(HostEvent{kind, job_line, std::move(text)});
}

}  // namespace nps::driver
