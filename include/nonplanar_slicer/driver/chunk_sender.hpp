// The streamer's side of the chunked G-code stream: which chunks of a job to send, from the driver's
// last status, so that the driver never gets more than it has room for and a lost chunk is re-sent.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "nonplanar_slicer/driver/chunk_assembler.hpp"

namespace nps::driver {

// The parts of a PrinterStatus message the streamer reads.
struct StreamStatus {
  std::string job_id;
  std::string state;  // idle | printing | paused | disconnected | done | cancelled | halted | error
  std::uint32_t next_seq = 0;
  std::vector<std::uint32_t> held_seqs;
  std::uint32_t room = 0;
  std::string message;
};

// Cuts one job into chunks and decides, each time it is asked, which to send. It sends nothing
// before it has seen a status; while the driver is busy with another job it waits; it never sends a
// seq at or beyond next_seq + room; a chunk sent and still neither received (below next_seq) nor
// held after 'resend_after_s' is sent again. Once the driver has named the job, a status without
// it means the driver lost it (restarted): that is a failure, not a reason to start over.
class ChunkSender {
 public:
  // 'chunk_lines' (at least 1) lines per chunk; 'lines' is the job's G-code, one line per entry.
  ChunkSender(std::string job_id, std::vector<std::string> lines, std::size_t chunk_lines,
              double resend_after_s);

  // Reads the driver's latest status (of any job).
  void on_status(const StreamStatus& status);
  // The seqs to publish now, in ascending order; they count as sent at 'now_s'.
  std::vector<std::uint32_t> seqs_to_send(double now_s);
  // The contents of chunk 'seq' (< chunk_count()).
  GcodeChunkContents chunk(std::uint32_t seq) const;

  std::uint32_t chunk_count() const { return chunk_count_; }
  const std::string& job_id() const { return job_id_; }
  // The driver reported the job done.
  bool done() const { return done_; }
  // Why the job will not finish (the driver reported it cancelled, halted or in error), if so.
  const std::optional<std::string>& failure() const { return failure_; }
  // The driver is busy with another job, named here (empty when it is not).
  const std::string& waiting_for_job() const { return waiting_for_job_; }

 private:
  std::string job_id_;
  std::vector<std::string> lines_;
  std::size_t chunk_lines_;
  double resend_after_s_;
  std::uint32_t chunk_count_;
  std::vector<std::optional<double>> sent_at_;  // per seq, when it was last sent
  std::optional<StreamStatus> status_;          // the latest status, job ours or another
  bool done_ = false;
  std::optional<std::string> failure_;
  std::string waiting_for_job_;
  bool driver_knew_job_ = false;  // a status named this job
};

}  // namespace nps::driver
