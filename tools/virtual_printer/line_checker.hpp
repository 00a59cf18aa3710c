// LineChecker: Marlin's acceptance of a received line (line number, checksum, M110 numbering).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace nps::virtual_printer {

struct CheckedLine {
  enum class Verdict {
    Empty,    // nothing to do (a blank or comment-only line): no answer at all
    Execute,  // run 'command' and answer ok
    Refused,  // answer Error:'error', Resend and ok; do not run
  };
  Verdict verdict = Verdict::Empty;
  std::string command;                  // without N<n>, *<cs> and comment, trimmed
  std::optional<std::int64_t> number;   // the line's N, if it had one (printcore starts with N-1)
  bool sets_numbering = false;          // an M110: the number that follows is set, not checked
  std::int64_t last_line_after = 0;     // the last line number once this line is accepted
  std::string error;                    // "checksum mismatch", ...
  bool duplicate = false;               // refused because its number was already executed
};

class LineChecker {
 public:
  // Judges 'raw' (one received line, no terminator) against the numbering; changes nothing.
  CheckedLine check(std::string_view raw) const;
  // The line was executed: its number becomes the last one.
  void accept(const CheckedLine& line) { last_line_ = line.last_line_after; }
  std::int64_t last_line() const { return last_line_; }

 private:
  std::int64_t last_line_ = 0;  // Marlin's gcode_LastN, a long
};

// The word a command starts with, upper-cased ("G1", "M110"), "" for none.
std::string command_word(std::string_view command);

}  // namespace nps::virtual_printer
