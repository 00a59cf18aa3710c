// VirtualPrinter: pacing the pty into the model, sending its answers, dropping and restoring the link.
#include "virtual_printer/virtual_printer.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "virtual_printer/monotonic_clock.hpp"

namespace nps::virtual_printer {

namespace {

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
      log_(options.log_path),
      model_(options.model, started_s_, [this](const std::string& command) { log_.executed(command); }) {}

void VirtualPrinter::run(int stop_fd) {
  link_.open();
  std::printf("ready %s\n", options_.link_path.c_str());
  std::fflush(stdout);
  for (bool stop = false; !stop;) {
    reconnect_if_due(monotonic_seconds());
    wait_for_events(stop_fd, monotonic_seconds(), stop);
    const double now_s = monotonic_seconds();
    model_.advance(now_s);
    if (model_.take_disconnect_request()) drop_link(now_s);
    send_output();
  }
}

void VirtualPrinter::wait_for_events(int stop_fd, double now_s, bool& stop) {
  double wake_s = std::min(model_.next_event_s(now_s), now_s + kMaxWaitS);
  if (reconnect_at_s_) wake_s = std::min(wake_s, *reconnect_at_s_);
  pollfd fds[2] = {{stop_fd, POLLIN, 0}, {link_.master_fd(), 0, 0}};
  if (link_.is_open()) {
    // Reading stops while the pacer has no allowance: bytes then wait in the pty, as on a wire.
    // An idle wire is watched for the host's next bytes, which start their wire time then.
    if (pacer_.idle() || pacer_.allowance(now_s) >= 1) fds[1].events |= POLLIN;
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
  if ((fds[1].revents & POLLIN) && pacer_.idle()) pacer_.wake(monotonic_seconds());
  else if (fds[1].revents & POLLIN) read_input(monotonic_seconds());
  else if (fds[1].revents & (POLLHUP | POLLERR)) usleep(10000);  // not expected while we hold the slave
}

void VirtualPrinter::read_input(double now_s) {
  const std::size_t allowed = std::min(pacer_.allowance(now_s), kMaxReadBytes);
  const std::string bytes = link_.read_available(allowed);
  if (bytes.size() < allowed) pacer_.go_idle();  // the host's bytes are all in
  if (bytes.empty()) return;
  pacer_.consume(bytes.size());
  model_.receive(bytes, now_s);
}

void VirtualPrinter::send_output() {
  for (const std::string& line : model_.take_output()) {
    if (link_.is_open()) link_.send(line + "\n");
  }
}

void VirtualPrinter::drop_link(double now_s) {
  link_.close();
  // Bytes on the wire are lost with the link, and so is what the printer says until it is back.
  model_.on_link_lost();
  reconnect_at_s_ = now_s + options_.reconnect_after_s;
}

void VirtualPrinter::reconnect_if_due(double now_s) {
  if (link_.is_open() || !reconnect_at_s_ || now_s < *reconnect_at_s_) return;
  try {
    link_.open();
    reconnect_at_s_.reset();
    model_.on_link_back();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nps_virtual_printer: cannot reconnect (trying again in %.0f s): %s\n", kRetryOpenS, e.what());
    reconnect_at_s_ = now_s + kRetryOpenS;
  }
}

void VirtualPrinter::finish() {
  link_.close();
  if (!options_.stats_path.empty()) {
    write_statistics(options_.stats_path, model_.statistics(), monotonic_seconds() - started_s_);
  }
}

}  // namespace nps::virtual_printer
