// The printer driver's health as diagnostic_msgs/DiagnosticArray on /diagnostics: port, firmware,
// temperatures, line rate, resends and lost oks, for rostopic echo, rqt_runtime_monitor and the
// diagnostic aggregator.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <ros/ros.h>

#include "nonplanar_slicer/PrinterStatus.h"

namespace nonplanar_slicer {

// Counts what crosses the serial line (it reads the wire, not the host's internals) and publishes
// one DiagnosticStatus about once a second. Not thread-safe: the driver's serial thread makes
// every call.
class DriverDiagnostics {
 public:
  // Publishes on /diagnostics through 'nh'; 'port' names the hardware.
  DriverDiagnostics(ros::NodeHandle nh, std::string port);

  // 'bytes' went out to the printer ("N12 G1 X5*71\n" lines).
  void OnWritten(std::string_view bytes, double now_s);
  // The printer sent 'line' (without its line end).
  void OnPrinterLine(std::string_view line);
  // Publishes when a second has passed since the last time: 'status' is the driver's status now.
  void PublishIfDue(const PrinterStatus& status, bool port_open, double now_s);

 private:
  ros::Publisher publisher_;
  std::string port_;
  std::string firmware_;              // from FIRMWARE_NAME: (M115) or the greeting after "start"
  bool greeting_expected_ = false;    // "start" was heard: the next echo names the firmware
  std::uint64_t lines_written_ = 0;   // lines, re-sent ones included
  std::uint64_t oks_ = 0;
  std::uint64_t resend_requests_ = 0;  // the printer asked for a line again (Resend:, rs)
  std::uint64_t lines_resent_ = 0;     // numbered lines written again, for any reason
  // Lines sent again with no resend request: the reply timeout ran out, an ok (or the line) was lost.
  std::uint64_t reply_timeouts_ = 0;
  // Oks that never came, seen in ADVANCED_OK's line numbers: "ok N12" after "ok N10" lost 11's.
  std::uint64_t lost_oks_ = 0;
  long long last_ok_line_ = -1;       // N of the last ADVANCED_OK, -1 before any or after M110
  std::uint64_t highest_written_ = 0;  // the highest line number since the last M110
  bool resend_requested_ = false;      // a resend request came since the last write
  double last_publish_s_ = -1.0;
  std::uint32_t lines_at_last_publish_ = 0;
  double lines_per_second_ = 0.0;
};

}  // namespace nonplanar_slicer
