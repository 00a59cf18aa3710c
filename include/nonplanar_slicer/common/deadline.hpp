// The time budget of one slicing job: checked at each stage and layer, it stops a job that runs too long.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

#include "nonplanar_slicer/common/error.hpp"

namespace nps {

class Deadline {
 public:
  // Starts a budget of 'seconds' (the option max_slicing_time_s) from now.
  explicit Deadline(double seconds) : seconds_(seconds), start_(std::chrono::steady_clock::now()) {}

  double elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  // Throws InputError naming the limit and 'stage' once the budget is spent. A robot cell waits
  // on the answer, so a runaway job must end with a reason rather than hold the slicer.
  void check(const std::string& stage) const {
    const double elapsed = elapsed_s();
    if (elapsed <= seconds_) return;
    char text[256];
    std::snprintf(text, sizeof text,
                  "slicing stopped in stage '%s' after %.3f s, over the limit max_slicing_time_s = %g s; "
                  "raise the option max_slicing_time_s for large or detailed parts",
                  stage.c_str(), elapsed, seconds_);
    throw InputError(text);
  }

 private:
  double seconds_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace nps
