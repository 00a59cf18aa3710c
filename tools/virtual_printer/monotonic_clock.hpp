// monotonic_seconds: the one clock of the virtual printer (pacing, dwell, heating, reports).
#pragma once

#include <chrono>

namespace nps::virtual_printer {

inline double monotonic_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace nps::virtual_printer
