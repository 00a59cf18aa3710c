// The printer driver's ROS node: takes G-code chunks on /printer/gcode, prints them through the
// Marlin host protocol on a serial port, and reports on /printer/status and /printer/joint_states.
#include "nonplanar_slicer/ros/printer_driver_node.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include <sensor_msgs/JointState.h>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/driver/gcode_line.hpp"

namespace nonplanar_slicer {
namespace {

namespace driver = nps::driver;

constexpr double kStatusPeriodS = 0.5;    // the 2 Hz heartbeat of /printer/status
constexpr double kProgressPeriodS = 0.1;  // progress alone (lines, layer, temperatures) at most this often
constexpr double kJointPeriodS = 0.1;
constexpr double kMPerMm = 0.001;

double SteadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// "0.2", "1", "250000": a number as a user would write it.
std::string NumberText(double seconds) {
  std::ostringstream text;
  text << seconds;
  return text.str();
}

// Reads the number parameter 'name' (default 'fallback'); it must be at least 'minimum', and whole
// when 'whole' is set.
double ReadNumber(const ros::NodeHandle& nh, const std::string& name, double fallback, double minimum,
                  bool whole) {
  double value = fallback;
  if (nh.hasParam(name) && !nh.getParam(name, value)) {
    throw nps::InputError("~" + name + " is not a number; give " + (whole ? "a whole number" : "a number") +
                          " of at least " + NumberText(minimum));
  }
  if (!std::isfinite(value) || value < minimum || (whole && value != std::floor(value))) {
    throw nps::InputError("~" + name + " is " + NumberText(value) + "; it must be " +
                          (whole ? "a whole number" : "a number") + " of at least " + NumberText(minimum));
  }
  return value;
}

// The streamer-facing part of a status: a change here is published at once.
bool SameStream(const PrinterStatus& a, const PrinterStatus& b) {
  return a.job_id == b.job_id && a.state == b.state && a.next_seq == b.next_seq &&
         a.held_seqs == b.held_seqs && a.room == b.room && a.message == b.message &&
         a.total_lines == b.total_lines;
}

bool SameProgress(const PrinterStatus& a, const PrinterStatus& b) {
  return a.lines_acknowledged == b.lines_acknowledged && a.layer == b.layer &&
         a.hotend_temperature == b.hotend_temperature && a.hotend_target == b.hotend_target &&
         a.bed_temperature == b.bed_temperature && a.bed_target == b.bed_target;
}

driver::GcodeChunkContents ToChunkContents(const GcodeChunk& chunk) {
  driver::GcodeChunkContents contents;
  contents.job_id = chunk.job_id;
  contents.seq = chunk.seq;
  contents.first_line = chunk.first_line;
  contents.lines = chunk.lines;
  contents.total_lines = chunk.total_lines;
  contents.last = chunk.last;
  return contents;
}

}  // namespace

PrinterDriverOptions ReadPrinterDriverOptions(const ros::NodeHandle& private_nh) {
  PrinterDriverOptions options;
  private_nh.param<std::string>("port", options.port, "");
  options.baud = static_cast<unsigned>(ReadNumber(private_nh, "baud", 250000, 1, true));
  options.host.lines_in_flight = static_cast<std::size_t>(ReadNumber(
      private_nh, "lines_in_flight", static_cast<double>(options.host.lines_in_flight), 1, true));
  options.host.reply_timeout_s = ReadNumber(private_nh, "reply_timeout", options.host.reply_timeout_s, 0.01, false);
  options.host.link_bytes_per_second = options.baud / 10.0;  // 8N1: ten bits a byte
  options.buffer_chunks = static_cast<std::size_t>(
      ReadNumber(private_nh, "buffer_chunks", static_cast<double>(options.buffer_chunks), 1, true));
  options.reconnect_interval_s =
      ReadNumber(private_nh, "reconnect_interval", options.reconnect_interval_s, 0.01, false);
  return options;
}

PrinterDriverNode::PrinterDriverNode(ros::NodeHandle nh, PrinterDriverOptions options)
    : nh_(std::move(nh)),
      options_(std::move(options)),
      host_(options_.host),
      assembler_(options_.buffer_chunks),
      // Enough lines to keep the link busy, few enough that the room follows the printer's pace.
      feed_limit_(std::max<std::size_t>(32, 4 * options_.host.lines_in_flight)) {
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw std::runtime_error("printer_driver_node: eventfd failed");
  ros::NodeHandle printer_nh(nh_, "printer");
  status_pub_ = printer_nh.advertise<PrinterStatus>("status", 10, true);
  joint_pub_ = printer_nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  chunk_sub_ = printer_nh.subscribe("gcode", 100, &PrinterDriverNode::OnChunk, this);
  pause_srv_ = printer_nh.advertiseService("pause", &PrinterDriverNode::OnPause, this);
  resume_srv_ = printer_nh.advertiseService("resume", &PrinterDriverNode::OnResume, this);
  cancel_srv_ = printer_nh.advertiseService("cancel", &PrinterDriverNode::OnCancel, this);
  estop_srv_ = printer_nh.advertiseService("emergency_stop", &PrinterDriverNode::OnEmergencyStop, this);
  diagnostics_ = std::make_unique<DriverDiagnostics>(nh_, options_.port);
  ROS_INFO("printer_driver_node: port '%s' at %u baud, %zu lines in flight, room %zu chunks; chunks on %s",
           options_.port.c_str(), options_.baud, options_.host.lines_in_flight, options_.buffer_chunks,
           chunk_sub_.getTopic().c_str());
  serial_thread_ = std::thread([this] { SerialLoop(); });
}

PrinterDriverNode::~PrinterDriverNode() {
  stopping_ = true;
  Wake();
  if (serial_thread_.joinable()) serial_thread_.join();
  close(wake_fd_);
}

void PrinterDriverNode::Wake() {
  const std::uint64_t one = 1;
  (void)!write(wake_fd_, &one, sizeof one);
}

void PrinterDriverNode::OnChunk(const GcodeChunk::ConstPtr& chunk) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const driver::ChunkVerdict verdict = assembler_.accept(ToChunkContents(*chunk));
    if (verdict.started_job) {
      const double now = SteadyNow();
      host_.start_job(now);
      if (!port_open_) host_.on_disconnect(now);
      head_.start_job();
      unacknowledged_.clear();
      job_started_ = true;
      end_of_job_given_ = false;
      message_.clear();
      ROS_INFO("printer_driver_node: job '%s' started (%u lines)", chunk->job_id.c_str(), chunk->total_lines);
    }
    if (verdict.kind == driver::ChunkVerdict::Kind::Refused) ReportError(verdict.reason);
  }
  Wake();
}

bool PrinterDriverNode::OnPause(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (host_.state() != driver::HostState::Printing) {
    response.message = "nothing to pause: the driver is " + StateName();
    return true;
  }
  host_.pause();
  Done("paused by printer/pause after line " + std::to_string(host_.acknowledged_job_lines()) + " of job '" +
           assembler_.job_id() + "'",
       response);
  return true;
}

bool PrinterDriverNode::OnResume(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (host_.state() != driver::HostState::Paused) {
    response.message = "nothing to resume: the driver is " + StateName();
    return true;
  }
  host_.resume();
  Done("resumed by printer/resume at line " + std::to_string(host_.acknowledged_job_lines()) + " of job '" +
           assembler_.job_id() + "'",
       response);
  return true;
}

bool PrinterDriverNode::OnCancel(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!assembler_.job_open()) {
    response.message = "no job to cancel: the driver is " + StateName();
    return true;
  }
  host_.cancel();
  assembler_.close_job();
  unacknowledged_.clear();
  Done("job '" + assembler_.job_id() + "' cancelled by printer/cancel after line " +
           std::to_string(host_.acknowledged_job_lines()),
       response);
  return true;
}

void PrinterDriverNode::Done(const std::string& what, std_srvs::Trigger::Response& response) {
  message_ = what;
  ROS_INFO("printer_driver_node: %s", what.c_str());
  response.success = true;
  response.message = what;
  Wake();
}

bool PrinterDriverNode::OnEmergencyStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
  std::unique_lock<std::mutex> lock(mutex_);
  host_.emergency_stop();
  estop_pending_ = true;
  if (assembler_.job_open()) assembler_.close_job();
  unacknowledged_.clear();
  ReportError("emergency stop by printer/emergency_stop: M112 sent ahead of the queue; the printer halts "
              "and needs a reset");
  Wake();
  // The serial thread writes M112 within milliseconds; the reply says whether it went out.
  const bool written = estop_written_.wait_for(lock, std::chrono::seconds(1), [this] { return !estop_pending_; });
  response.success = written;
  response.message = written ? "M112 sent to " + options_.port
                             : "M112 could not be written yet: port '" + options_.port +
                                   "' is not open; it goes out first when the port reopens";
  return true;
}

void PrinterDriverNode::ReportError(const std::string& message) {
  message_ = message;
  ROS_ERROR("printer_driver_node: %s", message.c_str());
}

void PrinterDriverNode::ReportWarning(const std::string& message) {
  message_ = message;
  ROS_WARN("printer_driver_node: %s", message.c_str());
}

std::string PrinterDriverNode::StateName() const {
  if (!job_started_ && host_.state() == driver::HostState::Idle) return "idle";
  return driver::to_string(host_.state());
}

PrinterStatus PrinterDriverNode::MakeStatus() const {
  PrinterStatus status;
  status.job_id = assembler_.job_id();
  status.state = StateName();
  status.next_seq = assembler_.next_seq();
  status.held_seqs = assembler_.held_seqs();
  status.room = assembler_.room();
  status.lines_acknowledged = job_started_ ? host_.acknowledged_job_lines() : 0;
  status.total_lines = assembler_.total_lines();
  status.layer = head_.layer();
  const driver::Temperatures& temperatures = host_.temperatures();
  status.hotend_temperature = temperatures.hotend;
  status.hotend_target = temperatures.hotend_target;
  status.bed_temperature = temperatures.bed;
  status.bed_target = temperatures.bed_target;
  status.message = message_;
  return status;
}

// ---- the serial thread ----

void PrinterDriverNode::SerialLoop() {
  while (!stopping_ && ros::ok()) {
    const double now = SteadyNow();
    const bool open = EnsurePortOpen(now);
    std::string output;
    bool carries_estop = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      FeedHost(now);
      output = host_.take_output(now);
      carries_estop = estop_pending_ && output.find("M112") != std::string::npos;
      HandleHostEvents();
    }
    if (open && !output.empty() && WriteToPort(output, now) && carries_estop) {
      std::lock_guard<std::mutex> lock(mutex_);
      estop_pending_ = false;
      estop_written_.notify_all();
    }
    ReadFromPort(port_ ? 0.02 : 0.05);
    PublishIfDue(SteadyNow());
  }
}

bool PrinterDriverNode::EnsurePortOpen(double now_s) {
  if (port_) return true;
  if (now_s < next_open_attempt_s_) return false;
  next_open_attempt_s_ = now_s + options_.reconnect_interval_s;
  std::string error;
  if (options_.port.empty()) {
    error = "~port is not set; give the serial device, e.g. _port:=/dev/ttyACM0";
  } else {
    try {
      port_ = std::make_unique<driver::SerialPort>(options_.port, options_.baud);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!port_) {
    if (!port_open_ && told_host_disconnected_ && error == last_open_error_) return false;  // said already
    last_open_error_ = error;
    ReportError(error + "; retrying every " + NumberText(options_.reconnect_interval_s) +
                " s (~reconnect_interval)");
    host_.on_disconnect(now_s);
    told_host_disconnected_ = true;
    return false;
  }
  partial_line_.clear();
  port_open_ = true;
  last_open_error_.clear();
  if (told_host_disconnected_) {
    host_.on_reconnect(now_s);
    told_host_disconnected_ = false;
    ReportWarning("port '" + options_.port + "' is open again; printing goes on from the first line the printer "
                  "had not acknowledged");
  } else {
    host_.on_connect(now_s);  // asks M115 what the firmware can do
    ROS_INFO("printer_driver_node: port '%s' open at %u baud", options_.port.c_str(), options_.baud);
  }
  return true;
}

void PrinterDriverNode::OnPortLost(const std::string& what, double now_s) {
  port_.reset();
  next_open_attempt_s_ = now_s + options_.reconnect_interval_s;
  std::lock_guard<std::mutex> lock(mutex_);
  port_open_ = false;
  last_open_error_.clear();
  ReportError("port '" + options_.port + "' was lost (" + what + "); the print waits and the port is reopened every " +
              NumberText(options_.reconnect_interval_s) + " s");
  host_.on_disconnect(now_s);
  told_host_disconnected_ = true;
}

bool PrinterDriverNode::WriteToPort(const std::string& bytes, double now_s) {
  try {
    port_->write_all(bytes, 1.0);
    diagnostics_->OnWritten(bytes, now_s);
    return true;
  } catch (const std::exception& e) {
    OnPortLost(e.what(), now_s);
    return false;
  }
}

void PrinterDriverNode::ReadFromPort(double timeout_s) {
  pollfd fds[2] = {{wake_fd_, POLLIN, 0}, {port_ ? port_->fd() : -1, POLLIN, 0}};
  const int timeout_ms = static_cast<int>(timeout_s * 1000);
  if (poll(fds, port_ ? 2 : 1, timeout_ms) <= 0) return;
  if (fds[0].revents & POLLIN) {
    std::uint64_t count = 0;
    (void)!read(wake_fd_, &count, sizeof count);
  }
  if (!port_ || fds[1].revents == 0) return;
  std::string bytes;
  try {
    bytes = port_->read_some(0.0);
  } catch (const std::exception& e) {
    OnPortLost(e.what(), SteadyNow());
    return;
  }
  partial_line_ += bytes;
  const double now = SteadyNow();
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t begin = 0;
  for (std::size_t end = partial_line_.find('\n'); end != std::string::npos;
       begin = end + 1, end = partial_line_.find('\n', begin)) {
    std::string_view line(partial_line_.data() + begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    host_.on_printer_line(line, now);
    diagnostics_->OnPrinterLine(line);
  }
  partial_line_.erase(0, begin);
  // A printer that never ends its line (noise on the wire) must not grow the buffer without end.
  constexpr std::size_t kLongestReply = 4096;
  if (partial_line_.size() > kLongestReply) {
    host_.on_printer_line(partial_line_, now);
    partial_line_.clear();
  }
  HandleHostEvents();
}

void PrinterDriverNode::FeedHost(double) {
  if (!job_started_) return;
  while (host_.queued_lines() < feed_limit_ && assembler_.has_line()) {
    // The host pauses the job the moment it is given a line it cannot send; hold such a line back
    // until every line before it is printed, so the print stops exactly there.
    if (host_.queued_lines() > 0 &&
        !driver::check_host_command(driver::strip_gcode_comment(assembler_.peek_line()),
                                    options_.host.max_numbered_length)
             .empty()) {
      break;
    }
    driver::JobLine line = *assembler_.take_line();
    // The host names lines in its errors by the number it is given: 1-based, as an editor counts.
    const std::string error = host_.enqueue(line.text, line.job_line + 1);
    unacknowledged_.push_back(std::move(line));
    if (!error.empty()) break;  // the host paused and reports it as an event
  }
  if (!end_of_job_given_ && assembler_.job_open() && assembler_.all_taken()) {
    host_.end_of_job();
    end_of_job_given_ = true;
  }
}

void PrinterDriverNode::HandleHostEvents() {
  for (const driver::HostEvent& event : host_.take_events()) {
    switch (event.kind) {
      case driver::HostEvent::Kind::Warning: ReportWarning(event.text); break;
      case driver::HostEvent::Kind::Info: ROS_INFO("printer_driver_node: %s", event.text.c_str()); break;
      case driver::HostEvent::Kind::Error: ReportError(event.text); break;
      case driver::HostEvent::Kind::Halted: ReportError("the printer halted: " + event.text); break;
      case driver::HostEvent::Kind::PrinterRestarted: ReportWarning("the printer restarted: " + event.text); break;
      case driver::HostEvent::Kind::Done:
        ROS_INFO("printer_driver_node: job '%s' done", assembler_.job_id().c_str());
        break;
      case driver::HostEvent::Kind::Acknowledged:
      case driver::HostEvent::Kind::Temperatures: break;  // read from the host's counters below
    }
  }
  const std::uint32_t acknowledged = host_.acknowledged_job_lines();
  while (!unacknowledged_.empty() && unacknowledged_.front().job_line < acknowledged) {
    head_.on_acknowledged_line(unacknowledged_.front().text);
    unacknowledged_.pop_front();
  }
  const driver::HostState state = host_.state();
  if (assembler_.job_open() && (state == driver::HostState::Done || state == driver::HostState::Cancelled ||
                                state == driver::HostState::Halted)) {
    assembler_.close_job();
  }
}

void PrinterDriverNode::PublishIfDue(double now_s) {
  PrinterStatus status;
  double x = 0, y = 0, z = 0;
  bool port_open = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status = MakeStatus();
    port_open = port_open_;
    x = head_.x_mm();
    y = head_.y_mm();
    z = head_.z_mm();
  }
  const bool stream_changed = !SameStream(status, last_status_);
  const bool progress_due = !SameProgress(status, last_status_) && now_s - last_progress_s_ >= kProgressPeriodS;
  if (last_status_s_ < 0 || stream_changed || progress_due || now_s - last_status_s_ >= kStatusPeriodS) {
    status.header.stamp = ros::Time::now();
    status_pub_.publish(status);
    last_status_ = status;
    last_status_s_ = now_s;
    last_progress_s_ = now_s;
  }
  if (now_s - last_joints_s_ >= kJointPeriodS) {
    sensor_msgs::JointState joints;
    joints.header.stamp = ros::Time::now();
    joints.name = {"x", "y", "z"};
    joints.position = {x * kMPerMm, y * kMPerMm, z * kMPerMm};
    joint_pub_.publish(joints);
    last_joints_s_ = now_s;
  }
  diagnostics_->PublishIfDue(status, port_open, now_s);
}

}  // namespace nonplanar_slicer
