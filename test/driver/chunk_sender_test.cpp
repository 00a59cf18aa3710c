// Tests of ChunkSender: it never sends beyond the driver's room, re-sends what got lost, waits for a
// busy driver and stops when the job is over; with ChunkAssembler over a lossy link every line arrives.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "nonplanar_slicer/driver/chunk_assembler.hpp"
#include "nonplanar_slicer/driver/chunk_sender.hpp"

namespace nps::driver {
namespace {

std::vector<std::string> numbered_lines(std::size_t count) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < count; ++i) lines.push_back("G1 X" + std::to_string(i));
  return lines;
}

StreamStatus status_of(const std::string& job, const std::string& state, std::uint32_t next_seq,
                       std::uint32_t room, std::vector<std::uint32_t> held = {}) {
  StreamStatus status;
  status.job_id = job;
  status.state = state;
  status.next_seq = next_seq;
  status.room = room;
  status.held_seqs = std::move(held);
  return status;
}

TEST(ChunkSender, CutsTheJobIntoChunksThatCoverEveryLineOnce) {
  const auto lines = numbered_lines(1001);
  ChunkSender sender("job", lines, 200, 1.0);
  ASSERT_EQ(sender.chunk_count(), 6u);
  std::vector<std::string> joined;
  for (std::uint32_t seq = 0; seq < sender.chunk_count(); ++seq) {
    const auto chunk = sender.chunk(seq);
    EXPECT_EQ(chunk.first_line, joined.size());
    EXPECT_EQ(chunk.total_lines, 1001u);
    EXPECT_EQ(chunk.last, seq == 5);
    joined.insert(joined.end(), chunk.lines.begin(), chunk.lines.end());
  }
  EXPECT_EQ(joined, lines);
}

TEST(ChunkSender, AnEmptyJobIsOneEmptyLastChunk) {
  ChunkSender sender("job", {}, 200, 1.0);
  ASSERT_EQ(sender.chunk_count(), 1u);
  EXPECT_TRUE(sender.chunk(0).last);
  EXPECT_TRUE(sender.chunk(0).lines.empty());
}

TEST(ChunkSender, SendsNothingBeforeAStatus) {
  ChunkSender sender("job", numbered_lines(10), 2, 1.0);
  EXPECT_TRUE(sender.seqs_to_send(0.0).empty());
}

TEST(ChunkSender, SendsNoFurtherThanTheRoom) {
  ChunkSender sender("job", numbered_lines(100), 2, 1.0);
  sender.on_status(status_of("", "idle", 0, 4));
  EXPECT_EQ(sender.seqs_to_send(0.0), (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_TRUE(sender.seqs_to_send(0.1).empty()) << "nothing new before the status moves";
  sender.on_status(status_of("job", "printing", 3, 2));
  EXPECT_EQ(sender.seqs_to_send(0.2), (std::vector<std::uint32_t>{4}))
      << "next_seq 3 + room 2: chunk 3 was sent 0.2 s ago, only 4 is new";
}

TEST(ChunkSender, ReSendsAMissingChunkAfterResendAfter) {
  ChunkSender sender("job", numbered_lines(100), 2, 1.0);
  sender.on_status(status_of("", "idle", 0, 4));
  sender.seqs_to_send(0.0);
  // Chunk 1 got lost: the driver holds 2 and 3.
  sender.on_status(status_of("job", "printing", 1, 4, {2, 3}));
  EXPECT_EQ(sender.seqs_to_send(0.5), (std::vector<std::uint32_t>{4})) << "too early to re-send 1";
  EXPECT_EQ(sender.seqs_to_send(1.0), (std::vector<std::uint32_t>{1}));
  EXPECT_TRUE(sender.seqs_to_send(1.2).empty());
}

TEST(ChunkSender, WaitsWhileTheDriverPrintsAnotherJob) {
  ChunkSender sender("job", numbered_lines(10), 2, 1.0);
  sender.on_status(status_of("other", "printing", 3, 8));
  EXPECT_TRUE(sender.seqs_to_send(0.0).empty());
  EXPECT_EQ(sender.waiting_for_job(), "other");
  sender.on_status(status_of("other", "done", 3, 8));
  EXPECT_EQ(sender.seqs_to_send(1.0).size(), 5u) << "a finished job leaves the driver free";
  EXPECT_TRUE(sender.waiting_for_job().empty());
}

TEST(ChunkSender, StopsWhenTheJobIsDoneOrCancelled) {
  ChunkSender done("job", numbered_lines(10), 2, 1.0);
  done.on_status(status_of("", "idle", 0, 8));
  done.seqs_to_send(0.0);
  done.on_status(status_of("job", "done", 5, 8));
  EXPECT_TRUE(done.done());
  EXPECT_TRUE(done.seqs_to_send(5.0).empty());

  ChunkSender cancelled("job", numbered_lines(10), 2, 1.0);
  cancelled.on_status(status_of("", "idle", 0, 2));
  cancelled.seqs_to_send(0.0);
  auto status = status_of("job", "cancelled", 1, 2);
  status.message = "cancelled by /printer/cancel";
  cancelled.on_status(status);
  ASSERT_TRUE(cancelled.failure().has_value());
  EXPECT_NE(cancelled.failure()->find("cancelled by /printer/cancel"), std::string::npos);
  EXPECT_TRUE(cancelled.seqs_to_send(5.0).empty());
}

TEST(ChunkSender, AJobIdTheDriverAlreadyEndedFails) {
  ChunkSender sender("job", numbered_lines(10), 2, 1.0);
  sender.on_status(status_of("job", "done", 5, 8));
  EXPECT_FALSE(sender.done());
  ASSERT_TRUE(sender.failure().has_value());
  EXPECT_NE(sender.failure()->find("new job id"), std::string::npos) << *sender.failure();
}

TEST(ChunkSender, ADriverThatForgotTheJobIsAFailureNotARestart) {
  ChunkSender sender("job", numbered_lines(100), 2, 1.0);
  sender.on_status(status_of("", "idle", 0, 4));
  sender.seqs_to_send(0.0);
  sender.on_status(status_of("job", "printing", 2, 4));
  sender.on_status(status_of("", "idle", 0, 8));  // the driver was restarted
  ASSERT_TRUE(sender.failure().has_value());
  EXPECT_NE(sender.failure()->find("no longer knows job 'job'"), std::string::npos) << *sender.failure();
  EXPECT_TRUE(sender.seqs_to_send(10.0).empty()) << "chunk 0 must not be sent again";
}

// Sender and assembler over a link that drops chunks and statuses; the printer takes a few lines per
// tick. Every line must come out once, in order, and the assembler must never refuse a chunk.
TEST(ChunkSender, WithTheAssemblerOverALossyLinkEveryLineArrivesOnceInOrder) {
  const auto lines = numbered_lines(2000);
  ChunkSender sender("job", lines, 7, 0.5);
  ChunkAssembler assembler(6);
  std::mt19937 random(3);
  std::bernoulli_distribution lost(0.2);
  std::vector<std::string> printed;
  auto status = [&] {
    auto s = status_of(assembler.job_open() ? assembler.job_id() : "", assembler.all_taken() ? "done" : "idle",
                       assembler.next_seq(), assembler.room(), assembler.held_seqs());
    if (assembler.job_open() && !assembler.all_taken()) s.state = "printing";
    return s;
  };
  sender.on_status(status());
  double now = 0;
  for (int tick = 0; tick < 100000 && !sender.done(); ++tick, now += 0.05) {
    for (auto seq : sender.seqs_to_send(now)) {
      if (lost(random)) continue;
      const auto verdict = assembler.accept(sender.chunk(seq));
      ASSERT_NE(verdict.kind, ChunkVerdict::Kind::Refused) << verdict.reason;
    }
    for (int i = 0; i < 5; ++i) {
      if (auto line = assembler.take_line()) printed.push_back(line->text);
    }
    if (!lost(random)) sender.on_status(status());
  }
  EXPECT_TRUE(sender.done());
  EXPECT_EQ(printed, lines);
}

}  // namespace
}  // namespace nps::driver
