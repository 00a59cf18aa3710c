// MarlinHost: line numbering, ok accounting under Marlin's buffering, flow control, resends and timeouts.
//
// What the host knows about a Marlin printer, and why (Marlin's queue.cpp):
// - The printer takes a numbered line into its command queue only if it is its last + 1, and
//   answers it with an ok once it is executed. Taken lines execute in order, so with plain oks the
//   k-th ok of executed lines answers line k (the host's own unnumbered commands are written alone,
//   or answer "ok T:" as M105 does, so they never blur the count).
// - A refused line is answered at once with "Resend: m" and an ok: lines before m are taken (their
//   oks may still come), that ok answers the refused line, and whatever was in the printer's RX
//   ring behind it is dropped without any answer. So after a resend request the host writes
//   nothing until the wire is quiet, then goes on from m.
// - A lost ok makes the plain count lag (never run ahead). An M105 written after line h answers
//   "ok T:..." only after every line before it is executed: if no resend request came since it was
//   written, every line up to h is then done. The host sends one now and then, and after a silence.
// - ADVANCED_OK's "ok N<n> ... B<b>" names the executed line and the free queue slots.
#include "nonplanar_slicer/driver/marlin_host.hpp"

#include <algorithm>

#include "nonplanar_slicer/driver/gcode_line.hpp"

namespace nps::driver {

namespace {

// Scheduling on a loaded machine delays the last bytes of a resend train beyond their wire time.
constexpr double kSettleMarginS = 0.02;

bool is_renumbering_command(const std::string& command) {
  return (command.rfind("M110", 0) == 0 || command.rfind("m110", 0) == 0) &&
         (command.size() == 4 || command[4] == ' ');
}

bool is_temperature_query(const std::string& command) {
  return (command.rfind("M105", 0) == 0 || command.rfind("m105", 0) == 0) &&
         (command.size() == 4 || command[4] == ' ');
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
  options_.printer_command_buffer = std::max<std::size_t>(1, options_.printer_command_buffer);
  options_.printer_rx_bytes = std::max<std::size_t>(options_.max_numbered_length + 1, options_.printer_rx_bytes);
  if (options_.link_bytes_per_second <= 0) options_.link_bytes_per_second = 25000;
}

void MarlinHost::on_connect(double now_s) {
  if (std::find(pending_controls_.begin(), pending_controls_.end(), Control::Capabilities) == pending_controls_.end())
    pending_controls_.push_back(Control::Capabilities);
  last_reply_s_ = now_s;
}

void MarlinHost::start_job(double now_s) {
  // Lines of an earlier job may still be in the printer's queue: a Sync waits for them first.
  quiet_ = highest_sent_ <= confirmed_ && controls_.empty();
  ++epoch_;
  unfinished_.clear();
  unconfirmed_.clear();
  next_number_ = 1;
  confirmed_ = 0;
  accepted_ = 0;
  highest_sent_ = 0;
  cursor_ = 1;
  acknowledged_job_lines_ = 0;
  job_ended_ = false;
  numbering_ready_ = false;
  renumber_value_ = 0;
  printer_restarted_ = false;
  emergency_stop_pending_ = false;
  settle_until_s_.reset();
  pending_controls_.erase(std::remove_if(pending_controls_.begin(), pending_controls_.end(),
                                         [](Control c) { return c == Control::Renumber || c == Control::Sync; }),
                          pending_controls_.end());
  pending_controls_.push_back(Control::Renumber);
  last_reply_s_ = now_s;
  last_poll_s_ = now_s;
  set_state(HostState::Printing);
}

std::string MarlinHost::enqueue(std::string_view raw_line, std::uint32_t job_line) {
  const std::string where = "job line " + std::to_string(job_line) + ": ";
  if (!job_running()) {
    return where + "no job is running (call start_job first; the host is " + to_string(effective_state()) + ")";
  }
  std::string command = strip_gcode_comment(raw_line);
  std::string problem;
  if (!command.empty()) {
    problem = is_renumbering_command(command)
                  ? "M110 would renumber the printer's lines; the host numbers them itself"
                  : check_host_command(command, options_.max_numbered_length, next_number_);
  }
  if (command.empty() || !problem.empty()) {
    unfinished_.push_back({job_line, 0, "", 0, false, false});
    if (!problem.empty()) fail(where + problem);
    finish_blank_and_confirmed_lines();
    return problem.empty() ? "" : where + problem;
  }
  JobLine line{job_line, next_number_, std::move(command)};
  line.bytes = numbered_gcode_line(line.n, line.command).size() + 1;
  line.long_running = is_long_running_command(line.command);
  line.reports_temperatures = is_temperature_query(line.command);
  ++next_number_;
  unfinished_.push_back(line);
  unconfirmed_.push_back(std::move(line));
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
    last_reply_s_ = now_s;
    restart_timer_ = false;
  }
  if (state_ == HostState::Paused || state_ == HostState::Halted || state_ == HostState::Error) return out;
  check_reply_timeout(out, now_s);
  if (settle_until_s_) {
    if (now_s < *settle_until_s_) return out;
    // The resend train is over: go on from the first line the printer did not take.
    settle_until_s_.reset();
    cursor_ = std::max(accepted_, confirmed_) + 1;
  }
  write_controls(out, now_s);
  if (!pending_controls_.empty() || control_written_alone_outstanding()) return out;
  if (state_ == HostState::Printing && numbering_ready_) write_lines(out, now_s);
  return out;
}

void MarlinHost::on_printer_line(std::string_view line, double now_s) {
  const PrinterReply reply = parse_printer_reply(line);
  if (reply.temperatures) on_temperatures(*reply.temperatures, now_s);
  if (reply.halted) {
    set_state(HostState::Halted);
    unfinished_.clear();
    unconfirmed_.clear();
    controls_.clear();
    pending_controls_.clear();
    add_event(HostEvent::Kind::Halted, std::string(line));  // the printer's own words
    return;
  }
  if (effective_state() == HostState::Halted) return;
  if (reply.start) {
    on_start();
    return;
  }
  if (reply.firmware_name || reply.capability) {
    on_capability_line(reply);
    return;
  }
  if (reply.busy) last_reply_s_ = now_s;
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
  if (reply.resend_line) {
    last_reply_s_ = now_s;
    on_resend(*reply.resend_line, now_s);
  }
  if (reply.ok) {
    last_reply_s_ = now_s;
    on_ok(reply, reply.temperatures.has_value());
  }
}

void MarlinHost::on_ok(const PrinterReply& reply, bool has_temperatures) {
  if (reply.ok_line || reply.ok_queue_free) advanced_ok_seen_ = true;
  const bool poll_outstanding = !controls_.empty() && (controls_.front().kind == Control::Poll ||
                                                       controls_.front().kind == Control::Sync);
  if (has_temperatures && poll_outstanding && !job_m105_in_flight()) {
    const ControlWrite answered = controls_.front();
    controls_.pop_front();
    on_control_answered(answered);
    return;
  }
  if (!has_temperatures && refusal_oks_due_ > 0) {
    --refusal_oks_due_;  // answers a refused line: nothing was executed
    return;
  }
  if (!controls_.empty() && controls_.front().kind != Control::Poll && controls_.front().kind != Control::Sync) {
    // Written alone, so this ok is its answer. Its B shows the queue with only it in: BUFSIZE - 1 free.
    if (reply.ok_queue_free) printer_buffer_ = *reply.ok_queue_free + 1;
    const ControlWrite answered = controls_.front();
    controls_.pop_front();
    on_control_answered(answered);
    return;
  }
  // An "ok T:" that no poll and no M105 of the job can explain answers nothing of ours.
  if (!numbering_ready_ || !job_active() || (has_temperatures && !job_m105_in_flight())) return;
  if (reply.ok_line) {
    const std::uint32_t n = *reply.ok_line;
    if (n == 0 || n > highest_sent_) return;  // an earlier numbering's
    accepted_ = std::max(accepted_, n);
    // The lines still queued behind n are taken: their bytes have left the RX ring.
    if (reply.ok_queue_free && printer_buffer_ > *reply.ok_queue_free && controls_.empty()) {
      const std::uint32_t queued = static_cast<std::uint32_t>(printer_buffer_ - *reply.ok_queue_free - 1);
      accepted_ = std::max(accepted_, std::min(highest_sent_, n + queued));
    }
    confirm_up_to(n);
  } else if (confirmed_ < highest_sent_) {
    confirm_up_to(confirmed_ + 1);
  }
}

void MarlinHost::on_control_answered(const ControlWrite& control) {
  const bool this_job = control.epoch == epoch_ && numbering_ready_ && job_active();
  switch (control.kind) {
    case Control::Sync:
      quiet_ = true;
      if (this_job) confirm_up_to(control.accepted_before);
      break;
    case Control::Poll:
      if (this_job) {
        const std::uint32_t done =
            control.trusted ? std::max(control.written_before, control.accepted_before) : control.accepted_before;
        accepted_ = std::max(accepted_, std::min(done, highest_sent_));
        confirm_up_to(std::min(done, highest_sent_));
      }
      break;
    case Control::Capabilities: {
      capabilities_.answered = true;
      if (capabilities_reported_) break;
      capabilities_reported_ = true;
      auto flag = [](const std::optional<bool>& value) { return !value ? "not reported" : *value ? "on" : "off"; };
      std::string text = "printer: firmware '" + (capabilities_.firmware_name.empty() ? std::string("unknown")
                                                                                       : capabilities_.firmware_name) +
                         "', ADVANCED_OK " + flag(capabilities_.advanced_ok) + ", EMERGENCY_PARSER " +
                         flag(capabilities_.emergency_parser) + "; sending at most " + std::to_string(window()) +
                         " lines and " + std::to_string(options_.printer_rx_bytes) + " bytes ahead";
      if (capabilities_.emergency_parser == false)
        text += " (without EMERGENCY_PARSER an M112 waits behind the queued lines)";
      add_event(HostEvent::Kind::Info, text);
      break;
    }
    case Control::Renumber:
      if (control.epoch != epoch_) break;
      numbering_ready_ = true;
      accepted_ = confirmed_ = renumber_value_;
      cursor_ = confirmed_ + 1;
      finish_blank_and_confirmed_lines();
      break;
  }
}

void MarlinHost::on_resend(std::uint32_t wanted, double now_s) {
  ++refusal_oks_due_;
  // The request may have flushed a poll from the printer's ring, or the lines before it.
  for (ControlWrite& control : controls_) control.trusted = false;
  if (!numbering_ready_ || exclusive_control_outstanding() || !job_active() || wanted == 0) return;
  const bool sync_outstanding = std::any_of(controls_.begin(), controls_.end(),
                                            [](const ControlWrite& c) { return c.kind == Control::Sync; });
  if (sync_outstanding) return;
  const std::uint32_t taken = wanted - 1;
  if (taken > highest_sent_) {
    fail("the printer asks for line " + std::to_string(wanted) + " but the host sent lines up to " +
         std::to_string(highest_sent_) + " only: the printer's line numbers do not follow this job's");
    return;
  }
  if (taken < confirmed_) {
    fail("the printer asks for line " + std::to_string(wanted) + " although it confirmed lines up to " +
         std::to_string(confirmed_) + ": it lost lines it had executed; the print cannot continue here");
    return;
  }
  accepted_ = std::max(accepted_, taken);
  // Lines written after the refused one are on the wire still, and each may draw a refusal of its
  // own: wait until they have all arrived (at most an RX ring's worth) before writing again.
  const double settle_s = 2.0 * static_cast<double>(options_.printer_rx_bytes) / options_.link_bytes_per_second +
                          kSettleMarginS;
  settle_until_s_ = std::max(settle_until_s_.value_or(0.0), now_s + settle_s);
}

void MarlinHost::on_start() {
  // A printer that starts up before the job's numbered lines go out loses nothing.
  if (highest_sent_ == 0 || !numbering_ready_ || !job_active()) return;
  printer_restarted_ = true;
  controls_.clear();
  refusal_oks_due_ = 0;
  settle_until_s_.reset();
  quiet_ = true;  // its queue is empty now
  set_state(HostState::Paused);
  add_event(HostEvent::Kind::PrinterRestarted,
            "the printer restarted (it sent 'start') with line " + std::to_string(confirmed_ + 1) +
                " of the job unconfirmed: it lost its position and heaters, so the print is paused");
}

void MarlinHost::on_capability_line(const PrinterReply& reply) {
  if (reply.firmware_name) capabilities_.firmware_name = *reply.firmware_name;
  if (reply.capability == "ADVANCED_OK") capabilities_.advanced_ok = reply.capability_enabled;
  if (reply.capability == "EMERGENCY_PARSER") capabilities_.emergency_parser = reply.capability_enabled;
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
  // While M109 or M190 waits, the reports are Marlin's sign of life (an M155 report is not: it comes
  // whatever happens to the oks).
  if (long_command_in_flight()) last_reply_s_ = now_s;
  add_event(HostEvent::Kind::Temperatures, "");
}

void MarlinHost::confirm_up_to(std::uint32_t n) {
  if (n <= confirmed_) return;
  while (!unconfirmed_.empty() && unconfirmed_.front().n <= n) unconfirmed_.pop_front();
  confirmed_ = n;
  accepted_ = std::max(accepted_, n);
  cursor_ = std::max(cursor_, n + 1);
  finish_blank_and_confirmed_lines();
}

void MarlinHost::finish_blank_and_confirmed_lines() {
  while (!unfinished_.empty() && unfinished_.front().n <= confirmed_ && (numbering_ready_ || unfinished_.front().n == 0)) {
    JobLine& line = unfinished_.front();
    if (line.n != 0) add_event(HostEvent::Kind::Acknowledged, std::move(line.command), line.job_line);
    ++acknowledged_job_lines_;
    unfinished_.pop_front();
  }
  if (job_ended_ && unfinished_.empty() && state_ == HostState::Printing && numbering_ready_) {
    state_ = HostState::Done;
    add_event(HostEvent::Kind::Done,
              "all " + std::to_string(acknowledged_job_lines_) + " job lines are acknowledged");
  }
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
    numbering_ready_ = false;
    renumber_value_ = confirmed_;
    accepted_ = confirmed_;
    cursor_ = confirmed_ + 1;
    pending_controls_.push_back(Control::Renumber);
  }
  finish_blank_and_confirmed_lines();
}

void MarlinHost::cancel() {
  if (!job_active()) return;
  unfinished_.clear();
  unconfirmed_.clear();
  pending_controls_.erase(std::remove(pending_controls_.begin(), pending_controls_.end(), Control::Renumber),
                          pending_controls_.end());
  job_ended_ = true;
  set_state(HostState::Cancelled);
}

void MarlinHost::emergency_stop() {
  emergency_stop_pending_ = true;
  unfinished_.clear();
  unconfirmed_.clear();
  pending_controls_.clear();
  job_ended_ = true;
  set_state(HostState::Halted);
}

void MarlinHost::on_disconnect(double now_s) {
  if (state_ == HostState::Disconnected) return;
  state_before_disconnect_ = state_;
  state_ = HostState::Disconnected;
  // Replies to what was written cannot come any more; the host's own commands go out again.
  for (auto control = controls_.rbegin(); control != controls_.rend(); ++control) {
    if (control->kind == Control::Capabilities || control->kind == Control::Renumber)
      pending_controls_.push_front(control->kind);
  }
  controls_.clear();
  refusal_oks_due_ = 0;
  settle_until_s_.reset();
  quiet_ = false;  // the printer may still be executing what it took
  last_reply_s_ = now_s;
}

void MarlinHost::on_reconnect(double now_s) {
  if (state_ != HostState::Disconnected) return;
  state_ = state_before_disconnect_;
  // The printer goes on from where its queue is: lines it took before the link dropped are
  // refused if sent again, and its resend request says where to go on.
  cursor_ = std::max(accepted_, confirmed_) + 1;
  on_connect(now_s);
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

bool MarlinHost::job_running() const {
  return job_active() && !job_ended_;
}

void MarlinHost::fail(const std::string& message) {
  add_event(HostEvent::Kind::Error, message);
  if (effective_state() == HostState::Printing) set_state(HostState::Paused);
}

void MarlinHost::add_event(HostEvent::Kind kind, std::string text, std::uint32_t job_line) {
  events_.push_back(HostEvent{kind, job_line, std::move(text)});
}

}  // namespace nps::driver
