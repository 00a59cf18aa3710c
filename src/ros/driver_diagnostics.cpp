// The printer driver's health as diagnostic_msgs/DiagnosticArray on /diagnostics.
#include "nonplanar_slicer/ros/driver_diagnostics.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include <diagnostic_msgs/DiagnosticArray.h>

#include "nonplanar_slicer/common/text.hpp"
#include "nonplanar_slicer/driver/printer_reply.hpp"

namespace nonplanar_slicer {
namespace {

constexpr double kPublishPeriodS = 1.0;

void Add(diagnostic_msgs::DiagnosticStatus& status, const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue pair;
  pair.key = key;
  pair.value = value;
  status.values.push_back(pair);
}

std::string Fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

// The number of a numbered line "N<n> ...", or -1.
long long LineNumber(std::string_view line) {
  if (line.size() < 2 || line[0] != 'N') return -1;
  char* end = nullptr;
  const std::string digits(line.substr(1, line.find(' ')));
  const long long n = std::strtoll(digits.c_str(), &end, 10);
  return end == digits.c_str() ? -1 : n;
}

}  // namespace

DriverDiagnostics::DriverDiagnostics(ros::NodeHandle nh, std::string port) : port_(std::move(port)) {
  publisher_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
}

void DriverDiagnostics::OnWritten(std::string_view bytes, double) {
  for (std::size_t begin = 0; begin < bytes.size();) {
    std::size_t end = bytes.find('\n', begin);
    if (end == std::string_view::npos) end = bytes.size();
    const std::string_view line = bytes.substr(begin, end - begin);
    begin = end + 1;
    if (line.empty()) continue;
    ++lines_written_;
    // "M110 N<n>" (plain or numbered) renumbers the printer: the count starts again from n.
    const auto renumber = line.find("M110 N");
    if (renumber != std::string_view::npos) {
      highest_written_ = static_cast<std::uint64_t>(std::max(0LL, LineNumber(line.substr(renumber + 5))));
      resend_requested_ = false;
      last_ok_line_ = -1;
      continue;
    }
    const long long n = LineNumber(line);
    if (n < 0) continue;
    if (static_cast<std::uint64_t>(n) <= highest_written_) {
      ++lines_resent_;
      // Sent again although the printer asked for nothing: the host's reply timeout ran out, so
      // the printer's answer (or the line itself) was lost on the way.
      if (!resend_requested_) ++reply_timeouts_;
    } else {
      highest_written_ = static_cast<std::uint64_t>(n);
    }
  }
  resend_requested_ = false;
}

void DriverDiagnostics::OnPrinterLine(std::string_view line) {
  const nps::driver::PrinterReply reply = nps::driver::parse_printer_reply(line);
  if (reply.ok) ++oks_;
  if (reply.ok && reply.ok_line) {
    const long long n = *reply.ok_line;
    if (last_ok_line_ >= 0 && n > last_ok_line_ + 1) lost_oks_ += static_cast<std::uint64_t>(n - last_ok_line_ - 1);
    // Lower: the printer was renumbered (M110) or restarted.
    last_ok_line_ = n;
  }
  if (reply.resend_line) {
    ++resend_requests_;
    resend_requested_ = true;
    // The lines behind a refused one are flushed unanswered and sent again: the oks' numbers go
    // on from the refused line, and a jump across the request is no lost ok.
    last_ok_line_ = -1;
  }
  const auto firmware = line.find("FIRMWARE_NAME:");
  if (firmware != std::string_view::npos) {
    const std::string_view rest = line.substr(firmware + 14);
    firmware_ = std::string(nps::trim_space(rest.substr(0, rest.find(" SOURCE_CODE_URL:"))));
  } else if (reply.start) {
    greeting_expected_ = true;
  } else if (greeting_expected_ && reply.echo) {
    firmware_ = std::string(nps::trim_space(*reply.echo));
    greeting_expected_ = false;
  }
}

void DriverDiagnostics::PublishIfDue(const PrinterStatus& status, bool port_open, double now_s) {
  if (last_publish_s_ >= 0.0 && now_s - last_publish_s_ < kPublishPeriodS) return;
  if (last_publish_s_ >= 0.0 && status.lines_acknowledged >= lines_at_last_publish_) {
    lines_per_second_ = (status.lines_acknowledged - lines_at_last_publish_) / (now_s - last_publish_s_);
  } else {
    lines_per_second_ = 0.0;  // the first report, or a new job started its count again
  }
  last_publish_s_ = now_s;
  lines_at_last_publish_ = status.lines_acknowledged;

  diagnostic_msgs::DiagnosticStatus health;
  health.name = "printer_driver: " + port_;
  health.hardware_id = port_;
  if (status.state == "halted" || status.state == "error") {
    health.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    health.message = status.state + ": " + status.message;
  } else if (!port_open) {
    health.level = diagnostic_msgs::DiagnosticStatus::WARN;
    health.message = "port not open: " + status.message;
  } else if (status.state == "paused") {
    health.level = diagnostic_msgs::DiagnosticStatus::WARN;
    health.message = "paused: " + status.message;
  } else {
    health.level = diagnostic_msgs::DiagnosticStatus::OK;
    health.message = status.state;
  }
  Add(health, "port", port_);
  Add(health, "port open", port_open ? "true" : "false");
  Add(health, "firmware", firmware_.empty() ? "unknown (no greeting heard)" : firmware_);
  Add(health, "state", status.state);
  Add(health, "job", status.job_id);
  Add(health, "hotend temperature (C)", Fixed(status.hotend_temperature, 1));
  Add(health, "hotend target (C)", Fixed(status.hotend_target, 1));
  Add(health, "bed temperature (C)", Fixed(status.bed_temperature, 1));
  Add(health, "bed target (C)", Fixed(status.bed_target, 1));
  Add(health, "lines acknowledged", std::to_string(status.lines_acknowledged));
  Add(health, "total lines", std::to_string(status.total_lines));
  Add(health, "lines/s", Fixed(lines_per_second_, 1));
  Add(health, "lines written", std::to_string(lines_written_));
  Add(health, "oks", std::to_string(oks_));
  Add(health, "resend requests", std::to_string(resend_requests_));
  Add(health, "lines resent", std::to_string(lines_resent_));
  Add(health, "reply timeouts", std::to_string(reply_timeouts_));
  Add(health, "lost oks", std::to_string(lost_oks_));
  Add(health, "last message", status.message);

  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  array.status.push_back(health);
  publisher_.publish(array);
}

}  // namespace nonplanar_slicer
