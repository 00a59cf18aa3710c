// Streams a G-code job to a printer driver as numbered chunks on printer/gcode, paced by the
// driver's printer/status (never beyond its room, lost chunks re-sent).
#include "nonplanar_slicer/ros/gcode_streamer.hpp"

#include <chrono>
#include <utility>

#include "nonplanar_slicer/GcodeChunk.h"
#include "nonplanar_slicer/common/error.hpp"

namespace nonplanar_slicer {
namespace {

double SteadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

nps::driver::StreamStatus ToStreamStatus(const PrinterStatus& status) {
  nps::driver::StreamStatus stream;
  stream.job_id = status.job_id;
  stream.state = status.state;
  stream.next_seq = status.next_seq;
  stream.held_seqs = status.held_seqs;
  stream.room = status.room;
  stream.message = status.message;
  return stream;
}

GcodeChunk ToChunkMessage(const nps::driver::GcodeChunkContents& contents) {
  GcodeChunk chunk;
  chunk.job_id = contents.job_id;
  chunk.seq = contents.seq;
  chunk.first_line = contents.first_line;
  chunk.lines = contents.lines;
  chunk.total_lines = contents.total_lines;
  chunk.last = contents.last;
  return chunk;
}

}  // namespace

GcodeStreamer::GcodeStreamer(ros::NodeHandle nh, GcodeStreamerOptions options)
    : nh_(std::move(nh)), options_(options) {
  if (options_.chunk_lines == 0) throw nps::InputError("chunk_lines is 0; a chunk needs at least 1 line");
  ros::NodeHandle printer_nh(nh_, "printer");
  // A queue as long as the driver's largest sensible room, so a burst of chunks is not dropped here.
  chunk_pub_ = printer_nh.advertise<GcodeChunk>("gcode", 100);
  status_sub_ = printer_nh.subscribe("status", 10, &GcodeStreamer::OnStatus, this);
  timer_ = nh_.createTimer(ros::Duration(0.05), &GcodeStreamer::OnTimer, this);
}

void GcodeStreamer::Start(const std::string& job_id, std::vector<std::string> lines) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sender_ && !sender_->done() && !sender_->failure()) {
    throw nps::InputError("cannot stream job '" + job_id + "': job '" + sender_->job_id() +
                          "' is still being streamed");
  }
  if (job_id.empty()) throw nps::InputError("the job id is empty; name the job");
  sender_ = std::make_unique<nps::driver::ChunkSender>(job_id, std::move(lines), options_.chunk_lines,
                                                       options_.resend_after_s);
  if (last_status_) sender_->on_status(ToStreamStatus(*last_status_));
  SendDue();
}

GcodeStreamer::Outcome GcodeStreamer::outcome() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!sender_) return Outcome::kIdle;
  if (sender_->done()) return Outcome::kDone;
  if (sender_->failure()) return Outcome::kFailed;
  return Outcome::kRunning;
}

std::string GcodeStreamer::failure() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sender_ && sender_->failure() ? *sender_->failure() : "";
}

std::optional<PrinterStatus> GcodeStreamer::last_status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_status_;
}

void GcodeStreamer::OnStatus(const PrinterStatus::ConstPtr& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_status_ = *status;
  if (!sender_) return;
  sender_->on_status(ToStreamStatus(*status));
  SendDue();
}

void GcodeStreamer::OnTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sender_) SendDue();
}

void GcodeStreamer::SendDue() {
  // Chunks published before the driver's subscription is connected would be lost (and re-sent a
  // second later): wait for it.
  if (chunk_pub_.getNumSubscribers() == 0) return;
  for (const std::uint32_t seq : sender_->seqs_to_send(SteadyNow())) {
    chunk_pub_.publish(ToChunkMessage(sender_->chunk(seq)));
  }
}

}  // namespace nonplanar_slicer
