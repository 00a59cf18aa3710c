// VirtualPrinter: reading, checking, executing and answering, one event at a time.
#include "virtual_printer/virtual_printer.hpp"

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "virtual_printer/monotonic_clock.hpp"

namespace nps::virtual_printer {

namespace {

const char* kHaltedMessage = "Error:Printer halted. kill() called!";
// Marlin's command buffer (BUFSIZE) and planner (BLOCK_BUFFER_SIZE), for ADVANCED_OK's B and P.
constexpr int kCommandBufferSize = 4;
constexpr int kPlannerSize = 16;
constexpr std::size_t kMaxReadBytes = 4096;
// The loop looks at the clock at least this often even with nothing scheduled.
constexpr double kMaxWaitS = 0.5;
constexpr double kRetryOpenS = 1.0;

}  // namespace

VirtualPrinter::VirtualPrinter(const PrinterOptions& options)
    : options_(options),
      started_s_(monotonic_seconds()),
      link_(options.link_path),
      pacer_(options.baud, started_s_),
      faults_(options.faults),
      machine_(options.machine, started_s_),
      log_(options.log_path) {}

void VirtualPrinter::run(int stop_fd) {
  link_.open();
  std::printf("ready %s\n", options_.link_path.c_str());
  std::fflush(stdout);
  for (bool stop = false; !stop;) {
    reconnect_if_due(monotonic_seconds());
    wait_for_events(stop_fd, monotonic_seconds(), stop);
    const double now_s = monotonic_seconds();
    execute(now_s);
    std::vector<std::string> reports;
    machine_.auto_report(now_s, reports);
    send_all(reports);
  }
}

void VirtualPrinter::wait_for_events(int stop_fd, double now_s, bool& stop) {
  double wake_s = std::min(machine_.next_event_s(now_s), now_s + kMaxWaitS);
  if (reconnect_at_s_) wake_s = std::min(wake_s, *reconnect_at_s_);
  pollfd fds[2] = {{stop_fd, POLLIN, 0}, {link_.master_fd(), 0, 0}};
  if (link_.is_open()) {
    // Reading stops while the pacer has no allowance: bytes then wait in the pty, as on a wire.
    if (pacer_.allowance(now_s) >= 1) fds[1].events |= POLLIN;
    else wake_s = std::min(wake_s, pacer_.next_read_s());
    if (link_.has_pending_output()) fds[1].events |= POLLOUT;
  }
  const double wait_s = std::max(0.0, wake_s - now_s);
  timespec timeout{static_cast<time_t>(wait_s), static_cast<long>((wait_s - std::floor(wait_s)) * 1e9)};
  const int ready = ppoll(fds, link_.is_open() ? 2 : 1, &timeout, nullptr);
  if (ready <= 0) return;
  if (fds[0].revents & POLLIN) {
    stop = true;
    return;
  }
  if (!link_.is_open()) return;
  if (fds[1].revents & POLLOUT) link_.flush();
  if (fds[1].revents & POLLIN) read_input(monotonic_seconds());
  else if (fds[1].revents & (POLLHUP | POLLERR)) usleep(10000);  // not expected while we hold the slave
}

void VirtualPrinter::read_input(double now_s) {
  const std::string bytes = link_.read_available(std::min(pacer_.allowance(now_s), kMaxReadBytes));
  if (bytes.empty()) return;
  pacer_.consume(bytes.size());
  statistics_.bytes_received += bytes.size();
  if (!greeted_) {
    // Marlin greets after a reset; ours waits for a host so the greeting is not lost.
    send("start");
    send("echo:Marlin virtual printer");
    greeted_ = true;
  }
  for (std::string& line : splitter_.feed(bytes)) receive_line(std::move(line));
}

void VirtualPrinter::receive_line(std::string line) {
  if (halted_) send(kHaltedMessage);
  else if (is_emergency_stop(line)) emergency_stop();
  else received_.push_back(std::move(line));
}

void VirtualPrinter::execute(double now_s) {
  std::vector<std::string> out;
  while (!halted_) {
    if (current_) {
      machine_.advance(now_s, out);
      send_all(out);
      if (machine_.running()) return;
      if (current_->stalling) {
        current_->stalling = false;
        begin_current(now_s);
      } else {
        finish_current(now_s);
      }
      continue;
    }
    if (received_.empty()) return;
    const std::string raw = std::move(received_.front());
    received_.pop_front();
    process(raw, now_s);
  }
}

void VirtualPrinter::process(const std::string& raw, double now_s) {
  const CheckedLine line = checker_.check(raw);
  if (line.verdict == CheckedLine::Verdict::Empty) return;
  if (line.verdict == CheckedLine::Verdict::Refused) {
    if (line.duplicate) ++statistics_.duplicates_refused;
    else if (line.error.rfind("Line Number", 0) == 0) ++statistics_.out_of_order_refused;
    else ++statistics_.checksum_errors;
    refuse(line.error);
    return;
  }
  // Faults hit job lines only: an M110 or an unnumbered line could not be recovered by a resend.
  const bool may_fault = line.number && !line.sets_numbering;
  const std::uint64_t position = numbered_lines_executed_;
  if (may_fault && faults_.garble(*line.number, position)) {
    ++statistics_.injected_checksum_errors;
    refuse("checksum mismatch");
    return;
  }
  // Not emplace(): clang judges the nested struct not default-constructible while the class is
  // still incomplete (its member initialisers), so optional::emplace() is refused there.
  current_ = RunningLine{};
  current_->line = line;
  current_->lose_ok = may_fault && faults_.lose_ok(position);
  if (may_fault && options_.busy_seconds > 0 && faults_.stall(position)) {
    ++statistics_.injected_busy_periods;
    current_->stalling = true;
    machine_.stall(options_.busy_seconds, now_s);
    return;
  }
  begin_current(now_s);
}

void VirtualPrinter::begin_current(double now_s) {
  const CheckedLine& line = current_->line;
  checker_.accept(line);
  if (line.sets_numbering) faults_.restart_numbering();
  else if (line.number) ++numbered_lines_executed_;
  if (!line.command.empty()) log_.executed(line.command);
  ++statistics_.lines_executed;
  std::vector<std::string> out;
  current_->ok_extra = machine_.start(line.command, now_s, out);
  send_all(out);
}

void VirtualPrinter::finish_current(double now_s) {
  const RunningLine done = std::move(*current_);
  current_.reset();
  const bool disconnect_here = options_.disconnect_at_line && !disconnected_once_ && done.line.number &&
                               *done.line.number == *options_.disconnect_at_line && !done.line.sets_numbering;
  if (disconnect_here) {
    // The link drops as the line finishes: its ok never leaves.
    disconnected_once_ = true;
    ++statistics_.injected_disconnects;
    drop_link(now_s);
  } else if (done.lose_ok) {
    ++statistics_.injected_lost_oks;
  } else {
    send_ok(done.ok_extra);
  }
}

void VirtualPrinter::refuse(const std::string& error) {
  const std::uint32_t last = checker_.last_line();
  send("Error:" + error + ", Last Line: " + std::to_string(last));
  send("Resend: " + std::to_string(last + 1));
  send_ok("");
}

void VirtualPrinter::emergency_stop() {
  // Everything received and not yet executed is dropped with the running command.
  received_.clear();
  current_.reset();
  machine_.halt();
  log_.executed("M112");
  ++statistics_.lines_executed;
  statistics_.halted = true;
  halted_ = true;
  send(kHaltedMessage);
}

void VirtualPrinter::drop_link(double now_s) {
  link_.close();
  // Bytes in transit are lost with the link; lines read and not yet executed too, so the host's
  // resends find the numbering exactly where the last executed line left it.
  splitter_.reset();
  received_.clear();
  reconnect_at_s_ = now_s + options_.reconnect_after_s;
}

void VirtualPrinter::reconnect_if_due(double now_s) {
  if (link_.is_open() || !reconnect_at_s_ || now_s < *reconnect_at_s_) return;
  try {
    link_.open();
    reconnect_at_s_.reset();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nps_virtual_printer: cannot reconnect (trying again in %.0f s): %s\n", kRetryOpenS, e.what());
    reconnect_at_s_ = now_s + kRetryOpenS;
  }
}

void VirtualPrinter::send_ok(const std::string& extra) {
  if (!extra.empty()) {
    send("ok" + extra);
  } else if (options_.advanced_ok) {
    const int buffer_free = std::max(0, kCommandBufferSize - static_cast<int>(received_.size()));
    send("ok N" + std::to_string(checker_.last_line()) + " P" + std::to_string(kPlannerSize) + " B" +
         std::to_string(buffer_free));
  } else {
    send("ok");
  }
  ++statistics_.oks_sent;
}

void VirtualPrinter::send(const std::string& line) {
  if (!link_.is_open()) return;
  link_.send(line + "\n");
  statistics_.bytes_sent += line.size() + 1;
}

void VirtualPrinter::send_all(std::vector<std::string>& lines) {
  for (const std::string& line : lines) send(line);
  lines.clear();
}

void VirtualPrinter::finish() {
  link_.close();
  if (!options_.stats_path.empty()) {
    write_statistics(options_.stats_path, statistics_, monotonic_seconds() - started_s_);
  }
}

}  // namespace nps::virtual_printer
