// MotionPlanner: Marlin's block buffer as a queue of move durations the head works through in time.
#pragma once

#include <cstddef>
#include <deque>

namespace nps::virtual_printer {

// A move handed to the planner is done as far as the command queue is concerned (Marlin sends its
// ok then); the planner holds 'blocks' moves and the head finishes them one after the other.
class MotionPlanner {
 public:
  explicit MotionPlanner(std::size_t blocks) : blocks_(blocks < 1 ? 1 : blocks) {}

  // Drops the blocks the head has finished by 'now_s'.
  void update(double now_s);
  bool full() const { return ends_s_.size() >= blocks_; }
  bool empty() const { return ends_s_.empty(); }
  std::size_t free_blocks() const { return blocks_ - ends_s_.size(); }
  // Appends a move of 'seconds'; it starts when the last block ends (or now, if the head is idle).
  void add(double seconds, double now_s);
  // When the running block ends (infinity when none runs).
  double next_finish_s() const;
  void clear() { ends_s_.clear(); }

 private:
  std::size_t blocks_;
  std::deque<double> ends_s_;  // end time of each planned block, in order
};

}  // namespace nps::virtual_printer
