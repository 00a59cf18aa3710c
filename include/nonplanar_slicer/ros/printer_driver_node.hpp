// The printer driver's ROS node: takes G-code chunks on /printer/gcode, prints them through the
// Marlin host protocol on a serial port, and reports on /printer/status, /printer/joint_states and
// /diagnostics.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "nonplanar_slicer/GcodeChunk.h"
#include "nonplanar_slicer/PrinterStatus.h"
#include "nonplanar_slicer/driver/chunk_assembler.hpp"
#include "nonplanar_slicer/driver/head_position.hpp"
#include "nonplanar_slicer/driver/marlin_host.hpp"
#include "nonplanar_slicer/driver/serial_port.hpp"
#include "nonplanar_slicer/ros/driver_diagnostics.hpp"

namespace nonplanar_slicer {

// The node's parameters, read once at start.
struct PrinterDriverOptions {
  std::string port;                   // ~port: the serial device (a pseudo-terminal works the same)
  unsigned baud = 250000;             // ~baud
  nps::driver::MarlinHostOptions host;  // ~lines_in_flight, ~reply_timeout
  std::size_t buffer_chunks = 8;      // ~buffer_chunks: chunks held at most (the streamers' room)
  double reconnect_interval_s = 1.0;  // ~reconnect_interval: how often a lost port is reopened
};

// Reads the options from 'private_nh'. Throws nps::InputError naming the parameter for a value
// outside what is allowed (a missing or vanished port is no error here: the node retries it).
PrinterDriverOptions ReadPrinterDriverOptions(const ros::NodeHandle& private_nh);

// Owns the node's handles and one serial thread. ROS callbacks and the serial thread share the
// host state machine, the chunk assembler and the head position under mutex_; the serial thread
// alone touches the port. The thread sleeps in poll() on the port and on a wake-up descriptor, so
// a reply, a new chunk or an emergency stop is handled at once.
class PrinterDriverNode {
 public:
  // Advertises printer/gcode, printer/status (latched), printer/joint_states and the services
  // printer/{pause,resume,cancel,emergency_stop} on 'nh', then opens the port and starts the thread.
  PrinterDriverNode(ros::NodeHandle nh, PrinterDriverOptions options);
  ~PrinterDriverNode();

 private:
  void OnChunk(const GcodeChunk::ConstPtr& chunk);
  bool OnPause(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);
  bool OnResume(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);
  bool OnCancel(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);
  bool OnEmergencyStop(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);

  // The serial thread: opens the port, moves bytes between it and the host, publishes.
  void SerialLoop();
  // Opens the port if it is closed and the retry interval has passed. Returns true when open.
  bool EnsurePortOpen(double now_s);
  // Closes a port that failed with 'what' and lets the host wait for it (print paused, not dropped).
  void OnPortLost(const std::string& what, double now_s);
  // Writes 'bytes' to the port; a failure closes it. Returns false when the port failed.
  bool WriteToPort(const std::string& bytes, double now_s);
  // Waits up to 'timeout_s' for the port or a wake-up, then hands what the printer said to the host.
  void ReadFromPort(double timeout_s);

  // All of the following run with mutex_ held.
  // Moves lines from the assembler into the host while its queue is short.
  void FeedHost(double now_s);
  // Logs the host's events, follows acknowledged lines and ends the job when the host did.
  void HandleHostEvents();
  void ReportError(const std::string& message);
  void ReportWarning(const std::string& message);
  PrinterStatus MakeStatus() const;
  std::string StateName() const;

  // Publishes the status when it changed (progress at most every 0.1 s) or 0.5 s passed, and the
  // joint states every 0.1 s.
  void PublishIfDue(double now_s);
  // Wakes the serial thread from poll().
  void Wake();
  // Answers a service call that did 'what': status message, log, reply, and a wake-up of the
  // serial thread (mutex_ held).
  void Done(const std::string& what, std_srvs::Trigger::Response& response);

  ros::NodeHandle nh_;
  PrinterDriverOptions options_;
  ros::Subscriber chunk_sub_;
  ros::Publisher status_pub_;
  ros::Publisher joint_pub_;
  ros::ServiceServer pause_srv_, resume_srv_, cancel_srv_, estop_srv_;

  std::mutex mutex_;
  std::condition_variable estop_written_;  // signalled when the serial thread wrote M112
  nps::driver::MarlinHost host_;
  nps::driver::ChunkAssembler assembler_;
  nps::driver::HeadPosition head_;
  std::deque<nps::driver::JobLine> unacknowledged_;  // enqueued in the host, not yet acknowledged
  bool job_started_ = false;      // a job was started on the host (else the state is "idle")
  bool end_of_job_given_ = false;  // host_.end_of_job() was called for the current job
  bool estop_pending_ = false;     // emergency_stop() called, M112 not yet written
  std::string message_;            // the last error or warning
  bool port_open_ = false;         // the serial thread has the port open
  bool told_host_disconnected_ = false;  // host_.on_disconnect() was called and not yet undone
  std::size_t feed_limit_;         // lines the host holds at most

  // Serial thread only.
  std::unique_ptr<DriverDiagnostics> diagnostics_;  // /diagnostics, from what crosses the port
  std::unique_ptr<nps::driver::SerialPort> port_;
  double next_open_attempt_s_ = 0;
  std::string last_open_error_;
  std::string partial_line_;       // printer bytes after the last '\n'
  PrinterStatus last_status_;
  double last_status_s_ = -1, last_progress_s_ = -1, last_joints_s_ = -1;

  int wake_fd_ = -1;
  std::atomic<bool> stopping_{false};
  std::thread serial_thread_;
};

}  // namespace nonplanar_slicer
