// The streamer's side of the chunked G-code stream: which chunks of a job to send, from the driver's
// last status, so that the driver never gets more than it has room for and a lost chunk is re-sent.
#include "nonplanar_slicer/driver/chunk_sender.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace nps::driver {
namespace {

// A driver in one of these states takes a new job.
bool takes_new_job(const std::string& state) {
  return state == "idle" || state == "done" || state == "cancelled";
}

}  // namespace

ChunkSender::ChunkSender(std::string job_id, std::vector<std::string> lines, std::size_t chunk_lines,
                         double resend_after_s)
    : job_id_(std::move(job_id)),
      lines_(std::move(lines)),
      chunk_lines_(chunk_lines),
      resend_after_s_(resend_after_s) {
  if (job_id_.empty()) throw std::invalid_argument("the job id is empty; name the job");
  if (chunk_lines_ == 0) throw std::invalid_argument("chunk_lines is 0; a chunk needs at least 1 line");
  // An empty job is still one (empty, last) chunk, so the driver hears of it and reports it done.
  chunk_count_ = static_cast<std::uint32_t>(std::max<std::size_t>(
      1, (lines_.size() + chunk_lines_ - 1) / chunk_lines_));
  sent_at_.resize(chunk_count_);
}

void ChunkSender::on_status(const StreamStatus& status) {
  status_ = status;
  waiting_for_job_.clear();
  if (status.job_id != job_id_) {
    if (driver_knew_job_) {
      // The driver took chunks of this job and now names another or none: it restarted or dropped
      // the job. Sending it again from chunk 0 would print the start a second time.
      failure_ = "the driver no longer knows job '" + job_id_ + "' (it now reports " +
                 (status.job_id.empty() ? std::string("no job") : "job '" + status.job_id + "'") + ", " +
                 status.state + "); was it restarted?";
      return;
    }
    if (!takes_new_job(status.state)) waiting_for_job_ = status.job_id;
    return;
  }
  driver_knew_job_ = true;
  const bool sent_any = std::any_of(sent_at_.begin(), sent_at_.end(), [](const auto& t) { return t.has_value(); });
  if (!sent_any && (status.state == "done" || status.state == "cancelled")) {
    // The driver ended a job of this id before we sent anything: it would refuse it again.
    failure_ = "the driver already ran a job named '" + job_id_ + "' (" + status.state +
               "); stream under a new job id";
  } else if (status.state == "done") {
    done_ = true;
  } else if (status.state == "cancelled" || status.state == "halted" || status.state == "error") {
    failure_ = "the driver reports job '" + job_id_ + "' " + status.state +
               (status.message.empty() ? "" : ": " + status.message);
  }
}

std::vector<std::uint32_t> ChunkSender::seqs_to_send(double now_s) {
  std::vector<std::uint32_t> seqs;
  if (!status_ || done_ || failure_) return seqs;
  const bool ours = status_->job_id == job_id_;
  if (!ours && !takes_new_job(status_->state)) return seqs;
  // Before the driver knows the job, its window is that of a fresh job: 0 .. room - 1.
  const std::uint32_t next_seq = ours ? status_->next_seq : 0;
  const std::vector<std::uint32_t> held = ours ? status_->held_seqs : std::vector<std::uint32_t>{};
  const std::uint64_t end = std::min<std::uint64_t>(chunk_count_,
                                                    std::uint64_t{next_seq} + status_->room);
  for (std::uint64_t seq = next_seq; seq < end; ++seq) {
    if (std::find(held.begin(), held.end(), seq) != held.end()) continue;
    auto& sent_at = sent_at_[seq];
    if (sent_at && now_s - *sent_at < resend_after_s_) continue;
    sent_at = now_s;
    seqs.push_back(static_cast<std::uint32_t>(seq));
  }
  return seqs;
}

GcodeChunkContents ChunkSender::chunk(std::uint32_t seq) const {
  if (seq >= chunk_count_) {
    throw std::out_of_range("chunk " + std::to_string(seq) + " of job '" + job_id_ + "' does not exist; it has " +
                            std::to_string(chunk_count_) + " chunks");
  }
  GcodeChunkContents chunk;
  chunk.job_id = job_id_;
  chunk.seq = seq;
  const std::size_t first = std::size_t{seq} * chunk_lines_;
  const std::size_t end = std::min(lines_.size(), first + chunk_lines_);
  chunk.first_line = static_cast<std::uint32_t>(first);
  if (first < end) chunk.lines.assign(lines_.begin() + first, lines_.begin() + end);
  chunk.total_lines = static_cast<std::uint32_t>(lines_.size());
  chunk.last = seq + 1 == chunk_count_;
  return chunk;
}

}  // namespace nps::driver
