// The printer's input side: bytes into lines, and the emergency parser that spots M112 in them.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace nps::virtual_printer {

// Splits the byte stream at '\n' or '\r' (either ends a line on Marlin); keeps an unfinished line.
class LineSplitter {
 public:
  // Returns the lines 'bytes' completed, without their terminators; empty lines are dropped.
  std::vector<std::string> feed(std::string_view bytes);
  // Forgets an unfinished line (its bytes were lost with the link).
  void reset() { partial_.clear(); }

 private:
  std::string partial_;
};

// True when 'line' is an emergency stop (M112, numbered or not): the emergency parser acts on it
// the moment it is read, without checking its checksum, ahead of everything queued.
bool is_emergency_stop(std::string_view line);

}  // namespace nps::virtual_printer
