// Tests of ChunkAssembler: every line of a job comes out once and in order whatever order the chunks
// arrive in, nothing beyond the room is taken, and chunks of other jobs are refused with a reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "nonplanar_slicer/driver/chunk_assembler.hpp"

namespace nps::driver {
namespace {

using Kind = ChunkVerdict::Kind;

// Chunk 'seq' of a job whose chunks hold 'per_chunk' lines "L<index>"; 'count' chunks in all.
GcodeChunkContents make_chunk(const std::string& job, std::uint32_t seq, std::uint32_t count,
                              std::uint32_t per_chunk = 3) {
  GcodeChunkContents chunk;
  chunk.job_id = job;
  chunk.seq = seq;
  chunk.first_line = seq * per_chunk;
  for (std::uint32_t i = 0; i < per_chunk; ++i) chunk.lines.push_back("L" + std::to_string(seq * per_chunk + i));
  chunk.total_lines = count * per_chunk;
  chunk.last = seq + 1 == count;
  return chunk;
}

std::vector<std::string> take_all(ChunkAssembler& assembler) {
  std::vector<std::string> lines;
  while (auto line = assembler.take_line()) {
    EXPECT_EQ("L" + std::to_string(line->job_line), line->text) << "the job_line names the line's place";
    lines.push_back(line->text);
  }
  return lines;
}

std::vector<std::string> expected_lines(std::uint32_t count, std::uint32_t per_chunk = 3) {
  std::vector<std::string> lines;
  for (std::uint32_t i = 0; i < count * per_chunk; ++i) lines.push_back("L" + std::to_string(i));
  return lines;
}

TEST(ChunkAssembler, InOrderChunksGiveEveryLineOnceInOrder) {
  ChunkAssembler assembler(4);
  std::vector<std::string> lines;
  for (std::uint32_t seq = 0; seq < 10; ++seq) {
    EXPECT_EQ(assembler.accept(make_chunk("a", seq, 10)).kind, Kind::Accepted) << "chunk " << seq;
    const auto some = take_all(assembler);
    lines.insert(lines.end(), some.begin(), some.end());
  }
  EXPECT_EQ(lines, expected_lines(10));
  EXPECT_TRUE(assembler.all_taken());
  EXPECT_EQ(assembler.total_lines(), 30u);
}

TEST(ChunkAssembler, ShuffledChunksWithinTheRoomComeOutInOrder) {
  std::mt19937 random(7);
  for (int round = 0; round < 20; ++round) {
    ChunkAssembler assembler(5);
    const std::uint32_t count = 23;
    std::vector<std::string> lines;
    std::uint32_t sent_up_to = 0;  // chunks below this one were offered
    while (!assembler.all_taken()) {
      // Offer the whole window in a random order, twice (duplicates must not matter).
      const std::uint32_t end = std::min(count, assembler.next_seq() + assembler.room());
      std::vector<std::uint32_t> seqs;
      for (std::uint32_t seq = assembler.next_seq(); seq < end; ++seq) seqs.push_back(seq), seqs.push_back(seq);
      std::shuffle(seqs.begin(), seqs.end(), random);
      for (auto seq : seqs) {
        const auto verdict = assembler.accept(make_chunk("a", seq, count));
        EXPECT_NE(verdict.kind, Kind::Refused) << verdict.reason;
      }
      sent_up_to = std::max(sent_up_to, end);
      // Take only part of what is ready, as a printer slower than the stream does.
      for (int i = 0; i < 4; ++i) {
        if (auto line = assembler.take_line()) lines.push_back(line->text);
      }
    }
    EXPECT_EQ(lines, expected_lines(count)) << "round " << round;
    EXPECT_EQ(sent_up_to, count);
  }
}

TEST(ChunkAssembler, HoldsEarlyChunksAndReportsThem) {
  ChunkAssembler assembler(4);
  EXPECT_EQ(assembler.accept(make_chunk("a", 2, 10)).kind, Kind::Accepted);
  EXPECT_EQ(assembler.accept(make_chunk("a", 1, 10)).kind, Kind::Accepted);
  EXPECT_FALSE(assembler.has_line()) << "chunk 0 is missing, nothing may come out";
  EXPECT_EQ(assembler.next_seq(), 0u);
  EXPECT_EQ(assembler.held_seqs(), (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(assembler.accept(make_chunk("a", 0, 10)).kind, Kind::Accepted);
  EXPECT_EQ(assembler.next_seq(), 3u);
  EXPECT_TRUE(assembler.held_seqs().empty());
  EXPECT_EQ(assembler.peek_line(), "L0");
  EXPECT_EQ(take_all(assembler).front(), "L0");
}

TEST(ChunkAssembler, RefusesChunksBeyondTheRoomAndSaysWhichItTakes) {
  ChunkAssembler assembler(4);
  const auto verdict = assembler.accept(make_chunk("a", 4, 10));
  EXPECT_EQ(verdict.kind, Kind::Refused);
  EXPECT_NE(verdict.reason.find("chunk 4 of job 'a'"), std::string::npos) << verdict.reason;
  EXPECT_NE(verdict.reason.find("0 .. 3"), std::string::npos) << verdict.reason;
  for (std::uint32_t seq = 0; seq < 3; ++seq) assembler.accept(make_chunk("a", seq, 10));
  // Three chunks wait for the printer: one more fits.
  EXPECT_EQ(assembler.room(), 1u);
  EXPECT_EQ(assembler.accept(make_chunk("a", 4, 10)).kind, Kind::Refused);
  EXPECT_EQ(assembler.accept(make_chunk("a", 3, 10)).kind, Kind::Accepted);
  EXPECT_EQ(assembler.room(), 0u);
  // Taking the lines of one chunk frees its place.
  for (int i = 0; i < 3; ++i) assembler.take_line();
  EXPECT_EQ(assembler.room(), 1u);
  EXPECT_EQ(assembler.accept(make_chunk("a", 4, 10)).kind, Kind::Accepted);
}

TEST(ChunkAssembler, NeverHoldsMoreThanItsBuffer) {
  ChunkAssembler assembler(3);
  std::uint32_t accepted = 0;
  for (std::uint32_t seq = 0; seq < 10; ++seq) {
    if (assembler.accept(make_chunk("a", 9 - seq, 10)).kind == Kind::Accepted) ++accepted;
  }
  EXPECT_LE(accepted, 3u);
}

TEST(ChunkAssembler, DuplicatesAreIgnoredQuietly) {
  ChunkAssembler assembler(4);
  assembler.accept(make_chunk("a", 0, 10));
  assembler.accept(make_chunk("a", 2, 10));
  EXPECT_EQ(assembler.accept(make_chunk("a", 0, 10)).kind, Kind::Duplicate);
  EXPECT_EQ(assembler.accept(make_chunk("a", 2, 10)).kind, Kind::Duplicate);
  take_all(assembler);
  EXPECT_EQ(assembler.accept(make_chunk("a", 0, 10)).kind, Kind::Duplicate)
      << "a chunk already printed must not print again";
  EXPECT_FALSE(assembler.has_line());
}

TEST(ChunkAssembler, RefusesAnotherJobWhileOneIsOpen) {
  ChunkAssembler assembler(4);
  assembler.accept(make_chunk("a", 0, 2));
  const auto verdict = assembler.accept(make_chunk("b", 0, 2));
  EXPECT_EQ(verdict.kind, Kind::Refused);
  EXPECT_NE(verdict.reason.find("'b'"), std::string::npos) << verdict.reason;
  EXPECT_NE(verdict.reason.find("printing job 'a'"), std::string::npos) << verdict.reason;
  EXPECT_EQ(assembler.job_id(), "a");
  EXPECT_EQ(take_all(assembler), (std::vector<std::string>{"L0", "L1", "L2"}));
}

TEST(ChunkAssembler, TakesANewJobOnceTheOldOneIsClosed) {
  ChunkAssembler assembler(4);
  assembler.accept(make_chunk("a", 0, 2));
  assembler.accept(make_chunk("a", 1, 2));
  take_all(assembler);
  EXPECT_TRUE(assembler.all_taken());
  assembler.close_job();
  EXPECT_EQ(assembler.job_id(), "a") << "the status still names the job that ended";
  const auto verdict = assembler.accept(make_chunk("b", 1, 2));
  EXPECT_EQ(verdict.kind, Kind::Accepted) << verdict.reason;
  EXPECT_TRUE(verdict.started_job);
  EXPECT_EQ(assembler.job_id(), "b");
  EXPECT_EQ(assembler.next_seq(), 0u);
  assembler.accept(make_chunk("b", 0, 2));
  EXPECT_EQ(take_all(assembler), expected_lines(2));
}

TEST(ChunkAssembler, AClosedJobIsNotPrintedAgain) {
  ChunkAssembler assembler(4);
  assembler.accept(make_chunk("a", 0, 2));
  assembler.close_job();  // cancelled with chunk 1 unsent
  EXPECT_FALSE(assembler.has_line()) << "cancel drops what was held";
  const auto verdict = assembler.accept(make_chunk("a", 1, 2));
  EXPECT_EQ(verdict.kind, Kind::Refused);
  EXPECT_NE(verdict.reason.find("new job id"), std::string::npos) << verdict.reason;
}

TEST(ChunkAssembler, NothingAfterTheLastChunk) {
  ChunkAssembler assembler(4);
  assembler.accept(make_chunk("a", 1, 2));
  EXPECT_EQ(assembler.accept(make_chunk("a", 2, 3)).kind, Kind::Refused);
  EXPECT_FALSE(assembler.all_received());
  assembler.accept(make_chunk("a", 0, 2));
  EXPECT_TRUE(assembler.all_received());
  EXPECT_FALSE(assembler.all_taken());
}

TEST(ChunkAssembler, AnEmptyLastChunkEndsTheJob) {
  ChunkAssembler assembler(4);
  GcodeChunkContents empty;
  empty.job_id = "a";
  empty.last = true;
  EXPECT_EQ(assembler.accept(empty).kind, Kind::Accepted);
  EXPECT_TRUE(assembler.all_taken());
  EXPECT_FALSE(assembler.take_line());
}

TEST(ChunkAssembler, RefusesAChunkWithoutJobId) {
  ChunkAssembler assembler(4);
  const auto verdict = assembler.accept(make_chunk("", 0, 2));
  EXPECT_EQ(verdict.kind, Kind::Refused);
  EXPECT_NE(verdict.reason.find("job_id is empty"), std::string::npos) << verdict.reason;
}

}  // namespace
}  // namespace nps::driver
