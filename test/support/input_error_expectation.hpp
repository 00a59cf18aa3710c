// Checks that a call throws nps::InputError whose message holds given words (path, problem, ...).
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "nonplanar_slicer/common/error.hpp"

namespace nps::testing {

// Returns a failure naming what was expected when 'call' does not throw InputError, or when its
// message misses one of 'expected_words'.
inline ::testing::AssertionResult throws_input_error(const std::function<void()>& call,
                                                     const std::vector<std::string>& expected_words) {
  try {
    call();
  } catch (const InputError& error) {
    const std::string message = error.what();
    for (const std::string& word : expected_words)
      if (message.find(word) == std::string::npos)
        return ::testing::AssertionFailure() << "InputError message \"" << message << "\" lacks \"" << word << "\"";
    return ::testing::AssertionSuccess();
  } catch (const std::exception& other) {
    return ::testing::AssertionFailure() << "expected InputError, got another exception: " << other.what();
  }
  return ::testing::AssertionFailure() << "expected InputError, but nothing was thrown";
}

}  // namespace nps::testing
