// The driver's side of the chunked G-code stream: takes numbered chunks of one job within a window,
// holds early ones, and hands the job's lines out once, in order.
#include "nonplanar_slicer/driver/chunk_assembler.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace nps::driver {

ChunkAssembler::ChunkAssembler(std::size_t buffer_chunks) : buffer_chunks_(buffer_chunks) {
  if (buffer_chunks_ == 0) {
    throw std::invalid_argument("buffer_chunks is 0; the driver must be able to hold at least 1 chunk");
  }
}

ChunkVerdict ChunkAssembler::accept(GcodeChunkContents chunk) {
  ChunkVerdict verdict;
  const std::string name = "chunk " + std::to_string(chunk.seq) + " of job '" + chunk.job_id + "'";
  if (chunk.job_id.empty()) {
    verdict.reason = name + " refused: the job_id is empty; name the job";
    return verdict;
  }
  const bool new_job = chunk.job_id != job_id_ || !job_open_;
  if (new_job) {
    if (job_open_) {
      verdict.reason = name + " refused: the driver is printing job '" + job_id_ +
                       "'; a new job is taken once that one is done or cancelled";
      return verdict;
    }
    if (closed_jobs_.count(chunk.job_id) != 0) {
      verdict.reason = name + " refused: job '" + chunk.job_id +
                       "' is over (done or cancelled); stream it again under a new job id";
      return verdict;
    }
    if (chunk.seq >= buffer_chunks_) {
      verdict.reason = name + " refused: it is out of the window; a new job starts with chunks 0 .. " +
                       std::to_string(buffer_chunks_ - 1) + " (room " + std::to_string(buffer_chunks_) + ")";
      return verdict;
    }
    start_job(chunk.job_id);
    verdict.started_job = true;
  } else {
    if (chunk.seq < next_seq_ || held_.count(chunk.seq) != 0) {
      verdict.kind = ChunkVerdict::Kind::Duplicate;
      verdict.reason = name + " was received before; ignored";
      return verdict;
    }
    verdict.reason = refusal_for_window(chunk);
    if (!verdict.reason.empty()) return verdict;
  }
  total_lines_ = std::max(total_lines_, chunk.total_lines);
  if (chunk.last) last_seq_ = chunk.seq;
  const std::uint32_t seq = chunk.seq;
  held_.emplace(seq, std::move(chunk));
  advance();
  verdict.kind = ChunkVerdict::Kind::Accepted;
  return verdict;
}

std::string ChunkAssembler::refusal_for_window(const GcodeChunkContents& chunk) const {
  const std::string name = "chunk " + std::to_string(chunk.seq) + " of job '" + chunk.job_id + "'";
  if (last_seq_ && chunk.seq > *last_seq_) {
    return name + " refused: chunk " + std::to_string(*last_seq_) + " was marked last";
  }
  if (chunk.last && !held_.empty() && held_.rbegin()->first > chunk.seq) {
    return name + " refused: it is marked last but chunk " + std::to_string(held_.rbegin()->first) +
           " came already";
  }
  const std::uint32_t end = next_seq_ + room();
  if (chunk.seq >= end) {
    const std::string window = room() == 0 ? "none until lines are printed"
                                           : std::to_string(next_seq_) + " .. " + std::to_string(end - 1);
    return name + " refused: it is out of the window; the driver takes chunks " + window +
           " (next_seq " + std::to_string(next_seq_) + ", room " + std::to_string(room()) + ")";
  }
  return "";
}

void ChunkAssembler::start_job(const std::string& job_id) {
  job_id_ = job_id;
  job_open_ = true;
  next_seq_ = 0;
  held_.clear();
  ready_.clear();
  taken_of_front_ = 0;
  lines_taken_ = 0;
  total_lines_ = 0;
  last_seq_.reset();
}

void ChunkAssembler::advance() {
  for (auto it = held_.find(next_seq_); it != held_.end(); it = held_.find(next_seq_)) {
    if (!it->second.lines.empty()) ready_.push_back(std::move(it->second));
    held_.erase(it);
    ++next_seq_;
  }
}

std::optional<JobLine> ChunkAssembler::take_line() {
  if (ready_.empty()) return std::nullopt;
  JobLine line{std::move(ready_.front().lines[taken_of_front_]), lines_taken_};
  ++lines_taken_;
  if (++taken_of_front_ == ready_.front().lines.size()) {
    ready_.pop_front();
    taken_of_front_ = 0;
  }
  return line;
}

bool ChunkAssembler::has_line() const { return !ready_.empty(); }

const std::string& ChunkAssembler::peek_line() const { return ready_.front().lines[taken_of_front_]; }

void ChunkAssembler::close_job() {
  if (!job_open_) return;
  closed_jobs_.insert(job_id_);
  job_open_ = false;
  held_.clear();
  ready_.clear();
  taken_of_front_ = 0;
}

std::vector<std::uint32_t> ChunkAssembler::held_seqs() const {
  std::vector<std::uint32_t> seqs;
  for (const auto& [seq, chunk] : held_) seqs.push_back(seq);
  return seqs;
}

std::uint32_t ChunkAssembler::room() const {
  if (!job_open_) return static_cast<std::uint32_t>(buffer_chunks_);
  // Held chunks lie inside the window, so only the in-order ones still being taken shrink it.
  return static_cast<std::uint32_t>(buffer_chunks_ - std::min(buffer_chunks_, ready_.size()));
}

}  // namespace nps::driver
