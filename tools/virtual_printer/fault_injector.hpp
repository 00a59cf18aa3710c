// FaultInjector: the seeded, reproducible choice of which lines suffer which fault.
#pragma once

#include <cstdint>
#include <set>
#include <vector>

namespace nps::virtual_printer {

struct FaultOptions {
  std::uint64_t seed = 1;
  std::vector<std::uint32_t> checksum_error_lines;  // line numbers garbled the first time they arrive
  double checksum_error_rate = 0.0;
  double lost_ok_rate = 0.0;
  double busy_rate = 0.0;
};

// Each decision is a hash of the seed, the fault kind and the position of the line in the
// stream (how many numbered lines were executed before it), not a draw from a shared generator:
// the same seed hits the same lines however the host's timing and resends interleave.
class FaultInjector {
 public:
  explicit FaultInjector(FaultOptions options) : options_(std::move(options)) {}

  // Whether the line that would be executed as the 'position'-th numbered line, numbered
  // 'line_number', arrives garbled. A garbled line's resend arrives intact.
  bool garble(std::uint32_t line_number, std::uint64_t position);
  bool stall(std::uint64_t position) const;
  bool lose_ok(std::uint64_t position) const;
  // A new numbering (M110): listed line numbers may be hit again.
  void restart_numbering() { garbled_line_numbers_.clear(); }

 private:
  enum class Kind : std::uint64_t { Checksum = 1, LostOk = 2, Busy = 3 };
  bool hits(Kind kind, std::uint64_t position, double rate) const;

  FaultOptions options_;
  std::set<std::uint32_t> garbled_line_numbers_;
  std::uint64_t last_garbled_position_ = UINT64_MAX;
};

}  // namespace nps::virtual_printer
