// MarlinHost's writing side: its own commands, the window of numbered lines, polls and timeouts.
#include <algorithm>
#include <cstdio>

#include "nonplanar_slicer/driver/gcode_line.hpp"
#include "nonplanar_slicer/driver/marlin_host.hpp"

namespace nps::driver {

namespace {

constexpr const char* kPoll = "M105";
constexpr std::size_t kPollBytes = 5;  // "M105\n"

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", seconds);
  return text;
}

}  // namespace

void MarlinHost::check_reply_timeout(std::string& out, double now_s) {
  const bool waiting = !controls_.empty() || numbered_in_flight() > 0;
  // Once a job is over, what it left in flight no longer matters (the next job syncs first).
  if (!waiting || (state_ != HostState::Printing && !exclusive_control_outstanding())) return;
  const double limit = long_command_in_flight() ? options_.long_command_timeout_s : options_.reply_timeout_s;
  if (now_s - last_reply_s_ < limit) return;
  last_reply_s_ = now_s;
  if (exclusive_control_outstanding() || (!controls_.empty() && controls_.front().kind == Control::Sync)) {
    // Lost (a printer that was still starting up, say): write it again.
    const Control kind = controls_.front().kind;
    controls_.clear();
    pending_controls_.push_front(kind);
    const char* what = kind == Control::Capabilities ? "M115" : kind == Control::Renumber ? "M110" : kPoll;
    add_event(HostEvent::Kind::Warning, std::string("no answer to ") + what + " for " + seconds_text(limit) +
                                            " s: sending it again");
    return;
  }
  // Silence with lines in flight: oks were lost (a busy printer says so). An M105 answers once
  // every line before it is executed. An older poll that never came back was flushed or lost;
  // should its answer still come, it must not be taken for a later poll's, so the new one only
  // confirms lines the printer is known to have taken.
  const bool poll_lost = !controls_.empty();
  controls_.clear();
  add_event(HostEvent::Kind::Warning, "no reply from the printer for " + seconds_text(limit) +
                                          " s: asking with M105 which lines it executed (line " +
                                          std::to_string(confirmed_ + 1) + " is not acknowledged)");
  write_poll(out, !poll_lost && !settle_until_s_);
  last_poll_s_ = now_s;
}

void MarlinHost::write_controls(std::string& out, double now_s) {
  if (!controls_.empty() || pending_controls_.empty()) return;
  // Written alone: first the printer's queue must hold nothing whose ok could be taken for its.
  if (!quiet_ && pending_controls_.front() != Control::Sync) pending_controls_.push_front(Control::Sync);
  const Control kind = pending_controls_.front();
  pending_controls_.pop_front();
  last_reply_s_ = now_s;
  switch (kind) {
    case Control::Sync: write_control(out, kind, kPoll, false); break;
    case Control::Capabilities: write_control(out, kind, "M115", false); break;
    case Control::Renumber: write_control(out, kind, "M110 N" + std::to_string(renumber_value_), false); break;
    case Control::Poll: break;  // never pending
  }
}

void MarlinHost::write_poll(std::string& out, bool trusted) { write_control(out, Control::Poll, kPoll, trusted); }

void MarlinHost::write_control(std::string& out, Control kind, const std::string& text, bool trusted) {
  out += text;
  out += '\n';
  controls_.push_back(ControlWrite{kind, epoch_, std::max(accepted_, confirmed_), cursor_ - 1, trusted, text.size() + 1});
  if (kind == Control::Poll) quiet_ = false;
}

void MarlinHost::write_numbered(std::string& out, std::uint32_t n) {
  const JobLine& line = unconfirmed_.at(n - confirmed_ - 1);
  out += numbered_gcode_line(n, line.command);
  out += '\n';
  highest_sent_ = std::max(highest_sent_, n);
  quiet_ = false;
}

void MarlinHost::write_lines(std::string& out, double now_s) {
  if (numbered_in_flight() == 0 && controls_.empty()) last_reply_s_ = now_s;
  const std::size_t buffer = advanced_ok() && printer_buffer_ > 0 ? printer_buffer_ : options_.printer_command_buffer;
  // Now and then an M105, so a lost plain ok costs half a reply timeout's window at most (and a lost
  // ADVANCED_OK that no later ok covers, with one line in flight, no more). It may go beyond
  // lines_in_flight, never beyond the printer's queue or RX ring.
  const bool poll_due = controls_.empty() && numbered_in_flight() > 0 &&
                        now_s - last_poll_s_ >= options_.reply_timeout_s / 2 && !job_m105_in_flight();
  if (poll_due && numbered_in_flight() + 1 <= buffer && unread_bytes() + kPollBytes <= options_.printer_rx_bytes) {
    write_poll(out, true);
    last_poll_s_ = now_s;
  }
  while (cursor_ < next_number_) {
    const std::size_t lines = numbered_in_flight();
    if (lines >= window() || lines + controls_.size() >= buffer) break;
    if (unread_bytes() + wire_bytes(cursor_) > options_.printer_rx_bytes) break;
    write_numbered(out, cursor_);
    ++cursor_;
  }
}

std::size_t MarlinHost::window() const {
  const std::size_t buffer = advanced_ok() && printer_buffer_ > 0 ? printer_buffer_ : options_.printer_command_buffer;
  return std::min(options_.lines_in_flight, buffer);
}

std::size_t MarlinHost::numbered_in_flight() const {
  if (!numbering_ready_ || cursor_ <= confirmed_ + 1) return 0;
  return cursor_ - 1 - confirmed_;
}

// Lines the printer has taken are in its queue, out of the ring; the rest may still be in it.
std::size_t MarlinHost::unread_bytes() const {
  std::size_t bytes = 0;
  for (const ControlWrite& control : controls_) bytes += control.bytes;
  if (!numbering_ready_) return bytes;
  for (std::uint32_t n = std::max(accepted_, confirmed_) + 1; n < cursor_; ++n) bytes += wire_bytes(n);
  return bytes;
}

std::size_t MarlinHost::wire_bytes(std::uint32_t n) const {
  if (n <= confirmed_ || n - confirmed_ > unconfirmed_.size()) return 0;
  return unconfirmed_[n - confirmed_ - 1].bytes;
}

bool MarlinHost::exclusive_control_outstanding() const {
  return std::any_of(controls_.begin(), controls_.end(), [](const ControlWrite& c) {
    return c.kind == Control::Capabilities || c.kind == Control::Renumber;
  });
}

bool MarlinHost::control_written_alone_outstanding() const {
  return std::any_of(controls_.begin(), controls_.end(), [](const ControlWrite& c) { return c.kind != Control::Poll; });
}

bool MarlinHost::job_m105_in_flight() const {
  for (const JobLine& line : unconfirmed_) {
    if (line.n >= cursor_) break;
    if (line.reports_temperatures) return true;
  }
  return false;
}

bool MarlinHost::long_command_in_flight() const {
  for (const JobLine& line : unconfirmed_) {
    if (line.n >= cursor_) break;
    if (line.long_running) return true;
  }
  return false;
}

bool MarlinHost::advanced_ok() const { return capabilities_.advanced_ok.value_or(false) || advanced_ok_seen_; }

}  // namespace nps::driver
