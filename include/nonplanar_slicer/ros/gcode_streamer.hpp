// Streams a G-code job to a printer driver as numbered chunks on printer/gcode, paced by the
// driver's printer/status (never beyond its room, lost chunks re-sent).
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <ros/ros.h>

#include "nonplanar_slicer/PrinterStatus.h"
#include "nonplanar_slicer/driver/chunk_sender.hpp"

namespace nonplanar_slicer {

struct GcodeStreamerOptions {
  std::size_t chunk_lines = 200;  // lines per chunk
  double resend_after_s = 1.0;    // a chunk the driver has not reported after this long is sent again
};

// One job at a time. Its callbacks (status, a 20 Hz timer for re-sends) run on the spinner of the
// node handle it is given, so the owner must spin.
class GcodeStreamer {
 public:
  enum class Outcome {
    kIdle,     // nothing streamed yet
    kRunning,  // chunks go out (or wait for room / for the driver to finish another job)
    kDone,     // the driver reported the job done
    kFailed,   // cancelled, halted or in error on the driver, see failure()
  };

  // Publishes on printer/gcode and listens on printer/status below 'nh'.
  GcodeStreamer(ros::NodeHandle nh, GcodeStreamerOptions options = {});

  // Starts streaming 'lines' (the job's G-code, one entry per line) as job 'job_id'. Throws
  // nps::InputError when a job is still running or 'job_id' is empty.
  void Start(const std::string& job_id, std::vector<std::string> lines);

  Outcome outcome() const;
  // Why the job failed (kFailed), in words.
  std::string failure() const;
  // The driver's latest status, if one arrived.
  std::optional<PrinterStatus> last_status() const;

 private:
  void OnStatus(const PrinterStatus::ConstPtr& status);
  void OnTimer(const ros::TimerEvent& event);
  // Publishes the chunks the sender wants now (mutex_ held).
  void SendDue();

  ros::NodeHandle nh_;
  GcodeStreamerOptions options_;
  ros::Publisher chunk_pub_;
  ros::Subscriber status_sub_;
  ros::Timer timer_;
  mutable std::mutex mutex_;
  std::unique_ptr<nps::driver::ChunkSender> sender_;
  std::optional<PrinterStatus> last_status_;
};

}  // namespace nonplanar_slicer
