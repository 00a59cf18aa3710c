// The driver's side of the chunked G-code stream: takes numbered chunks of one job within a window,
// holds early ones, and hands the job's lines out once, in order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace nps::driver {

// The contents of one GcodeChunk message, without ROS.
struct GcodeChunkContents {
  std::string job_id;
  std::uint32_t seq = 0;         // 0, 1, 2, ... within the job
  std::uint32_t first_line = 0;  // index in the job of lines[0]
  std::vector<std::string> lines;
  std::uint32_t total_lines = 0;  // 0 = not known
  bool last = false;
};

// What became of a chunk offered to ChunkAssembler::accept.
struct ChunkVerdict {
  enum class Kind {
    Accepted,   // new: held or ready to hand out
    Duplicate,  // already received; ignored (streamers re-send after a timeout, so this is normal)
    Refused,    // not taken; 'reason' says why in words
  };
  Kind kind = Kind::Refused;
  bool started_job = false;  // Accepted and the first chunk of a new job
  std::string reason;
};

// One line of the job as the streamer sent it, with its 0-based index in the job.
struct JobLine {
  std::string text;
  std::uint32_t job_line = 0;
};

// Reassembles one job at a time. The window: chunks next_seq() .. next_seq() + room() - 1 may be
// sent; a chunk is counted against 'buffer_chunks' from its arrival until its last line was taken,
// so room() shrinks while the printer is slower than the stream and a streamer that respects it
// never makes the driver hold more than 'buffer_chunks' chunks.
class ChunkAssembler {
 public:
  // 'buffer_chunks' (at least 1) is how many chunks the driver holds at most.
  explicit ChunkAssembler(std::size_t buffer_chunks);

  // Offers 'chunk'. A chunk of another job than the current one starts that job only when no job
  // is open (none yet, or close_job() was called); a job id that was closed before is refused, so
  // a late re-send of a finished job cannot print it twice.
  ChunkVerdict accept(GcodeChunkContents chunk);

  // The next line in job order, or nothing when the next chunk has not arrived (or the job is over).
  std::optional<JobLine> take_line();
  bool has_line() const;
  // The line take_line() gives next (has_line() must be true).
  const std::string& peek_line() const;

  // Ends the current job (done, cancelled or halted): drops what it held. The next chunk of a new
  // job id starts that job.
  void close_job();

  const std::string& job_id() const { return job_id_; }
  bool job_open() const { return job_open_; }
  std::uint32_t next_seq() const { return next_seq_; }
  std::vector<std::uint32_t> held_seqs() const;
  std::uint32_t room() const;
  // The job's length as the chunks announce it (0 while unknown).
  std::uint32_t total_lines() const { return total_lines_; }
  // The last chunk and every one before it arrived.
  bool all_received() const { return last_seq_.has_value() && next_seq_ > *last_seq_; }
  // all_received() and every line was taken.
  bool all_taken() const { return all_received() && ready_.empty(); }

 private:
  std::string refusal_for_window(const GcodeChunkContents& chunk) const;
  void start_job(const std::string& job_id);
  // Moves chunk next_seq_ (and the held ones after it) to the ready queue.
  void advance();

  std::size_t buffer_chunks_;
  std::string job_id_;
  bool job_open_ = false;
  std::set<std::string> closed_jobs_;
  std::uint32_t next_seq_ = 0;
  std::map<std::uint32_t, GcodeChunkContents> held_;  // seq > next_seq_
  std::deque<GcodeChunkContents> ready_;               // seq < next_seq_, in order, not all taken
  std::size_t taken_of_front_ = 0;                     // lines of ready_.front() already taken
  std::uint32_t lines_taken_ = 0;
  std::uint32_t total_lines_ = 0;
  std::optional<std::uint32_t> last_seq_;
};

}  // namespace nps::driver
