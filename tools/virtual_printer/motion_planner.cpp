// MotionPlanner: block bookkeeping in time.
#include "virtual_printer/motion_planner.hpp"

#include <algorithm>
#include <limits>

namespace nps::virtual_printer {

void MotionPlanner::update(double now_s) {
  while (!ends_s_.empty() && ends_s_.front() <= now_s) ends_s_.pop_front();
}

void MotionPlanner::add(double seconds, double now_s) {
  const double start_s = ends_s_.empty() ? now_s : std::max(now_s, ends_s_.back());
  ends_s_.push_back(start_s + seconds);
}

double MotionPlanner::next_finish_s() const {
  return ends_s_.empty() ? std::numeric_limits<double>::infinity() : ends_s_.front();
}

}  // namespace nps::virtual_printer
