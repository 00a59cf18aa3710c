// FaultInjector: hash-based fault decisions.
#include "virtual_printer/fault_injector.hpp"

#include <algorithm>

namespace nps::virtual_printer {

namespace {

// A 64-bit mixing function (SplitMix64's finaliser): nearby inputs give unrelated outputs.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

bool FaultInjector::hits(Kind kind, std::uint64_t position, double rate) const {
  if (rate <= 0) return false;
  const std::uint64_t h = mix(mix(mix(options_.seed) ^ static_cast<std::uint64_t>(kind)) ^ position);
  const double uniform = static_cast<double>(h >> 11) * 0x1.0p-53;  // [0, 1)
  return uniform < rate;
}

bool FaultInjector::garble(std::uint32_t line_number, std::uint64_t position) {
  const auto& listed = options_.checksum_error_lines;
  if (std::find(listed.begin(), listed.end(), line_number) != listed.end() &&
      garbled_line_numbers_.insert(line_number).second) {
    return true;
  }
  if (position != last_garbled_position_ && hits(Kind::Checksum, position, options_.checksum_error_rate)) {
    last_garbled_position_ = position;
    return true;
  }
  return false;
}

bool FaultInjector::stall(std::uint64_t position) const { return hits(Kind::Busy, position, options_.busy_rate); }

bool FaultInjector::lose_ok(std::uint64_t position) const { return hits(Kind::LostOk, position, options_.lost_ok_rate); }

}  // namespace nps::virtual_printer
