// Progress reporting and cancellation: the core calls back, the caller decides what to show.
#pragma once

#include <functional>
#include <string>

#include "nonplanar_slicer/common/error.hpp"

namespace nps {

struct Progress {
  std::string stage;      // "read", "slice", "classify", "toolpaths", "gcode", ...
  double fraction = 0.0;  // 0..1 within the whole job
  int layer = -1;         // layer being worked on, -1 when not per layer
};

// Returns false to ask the core to stop; the core then throws nps::Cancelled.
using ProgressCallback = std::function<bool(const Progress&)>;

// Calls 'callback' (if any) and throws Cancelled when it asks to stop.
inline void report_progress(const ProgressCallback& callback, const Progress& progress) {
  if (callback && !callback(progress)) throw Cancelled();
}

}  // namespace nps
