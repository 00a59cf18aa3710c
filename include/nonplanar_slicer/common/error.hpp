// Error types of the core: bad input is reported by exception, never by aborting the process.
#pragma once

#include <stdexcept>
#include <string>

namespace nps {

// Raised for input a user can fix: a bad file, option or request. The message names the input,
// the problem and what is allowed.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Raised when the progress callback asked to stop.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("slicing was cancelled") {}
};

}  // namespace nps
