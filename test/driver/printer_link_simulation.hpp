// PrinterLinkSimulation: MarlinHost and the virtual printer's MarlinModel joined by a paced wire, in simulated time.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nonplanar_slicer/driver/marlin_host.hpp"
#include "virtual_printer/marlin_model.hpp"

namespace nps::driver::testing {

namespace vp = nps::virtual_printer;

// The host's bytes reach the printer at the wire's rate, in steps of 'step_s'; the printer's lines
// reach the host at once. The printer is the one model nps_virtual_printer runs on a pty, and it
// shares no code with the host.
class PrinterLinkSimulation {
 public:
  static constexpr double kStepS = 0.0005;

  PrinterLinkSimulation(MarlinHost& host, vp::MarlinModelOptions printer_options, double bytes_per_second = 25000)
      : host_(host), printer_options_(std::move(printer_options)), bytes_per_second_(bytes_per_second) {
    restart_printer();
  }

  // A fresh printer (a reset): it has forgotten everything and greets the next bytes with "start".
  void restart_printer() {
    printer_ = std::make_unique<vp::MarlinModel>(printer_options_, now_s_,
                                                 [this](const std::string& command) { executed.push_back(command); });
    wire_.clear();
  }

  // Starts a job of 'job' (job lines count from 1) and runs until the host is done, 'keep_going'
  // returns false or 'max_s' of simulated time have passed.
  void print(const std::vector<std::string>& job, double max_s = 600,
             const std::function<bool(double)>& keep_going = [](double) { return true; }) {
    if (!connected_) {
      host_.on_connect(now_s_);
      connected_ = true;
    }
    host_.start_job(now_s_);
    for (std::size_t i = 0; i < job.size(); ++i) {
      const std::string error = host_.enqueue(job[i], static_cast<std::uint32_t>(i + 1));
      if (!error.empty()) enqueue_errors.push_back(error);
    }
    host_.end_of_job();
    run_until([this] { return host_.state() == HostState::Done; }, max_s, keep_going);
  }

  void run_until(const std::function<bool()>& done, double max_s,
                 const std::function<bool(double)>& keep_going = [](double) { return true; }) {
    const double end_s = now_s_ + max_s;
    while (now_s_ < end_s && !done() && keep_going(now_s_)) step();
  }

  void step() {
    if (link_up_) wire_ += host_.take_output(now_s_);
    credit_ = std::min(credit_ + bytes_per_second_ * kStepS, std::max(1.0, bytes_per_second_ * kStepS));
    const std::size_t n = std::min(wire_.size(), static_cast<std::size_t>(std::floor(credit_)));
    if (n > 0) {
      credit_ -= static_cast<double>(n);
      printer_->receive(std::string_view(wire_).substr(0, n), now_s_);
      wire_.erase(0, n);
    }
    printer_->advance(now_s_);
    if (printer_->take_disconnect_request()) drop_link(reconnect_after_s);
    if (!link_up_ && now_s_ >= link_back_s_) {
      link_up_ = true;
      printer_->on_link_back();
      host_.on_reconnect(now_s_);
    }
    for (const std::string& line : printer_->take_output()) {
      if (link_up_) host_.on_printer_line(line, now_s_);
    }
    for (HostEvent& event : host_.take_events()) events.push_back(std::move(event));
    now_s_ += kStepS;
  }

  // The link drops for 'seconds': bytes on the wire are lost both ways.
  void drop_link(double seconds) {
    link_up_ = false;
    wire_.clear();
    printer_->on_link_lost();
    host_.on_disconnect(now_s_);
    link_back_s_ = now_s_ + seconds;
  }

  // What the printer executed of the job: without the host's own M110, M105 polls and M115.
  std::vector<std::string> job_commands_executed() const {
    std::vector<std::string> commands;
    for (const std::string& command : executed) {
      if (command == "M105" || command == "M115" || command.rfind("M110", 0) == 0) continue;
      commands.push_back(command);
    }
    return commands;
  }

  const vp::PrinterStatistics& printer_statistics() const { return printer_->statistics(); }
  double now_s() const { return now_s_; }

  std::vector<std::string> executed;  // every command the printer executed, in order
  std::vector<HostEvent> events;      // every event of the host
  std::vector<std::string> enqueue_errors;
  double reconnect_after_s = 1.0;

 private:
  MarlinHost& host_;
  vp::MarlinModelOptions printer_options_;
  double bytes_per_second_;
  std::unique_ptr<vp::MarlinModel> printer_;
  std::string wire_;
  double credit_ = 0;
  double now_s_ = 0;
  bool connected_ = false;
  bool link_up_ = true;
  double link_back_s_ = 0;
};

}  // namespace nps::driver::testing
