// BytePacer: the token bucket that paces the printer's reading to its baud rate.
#include "virtual_printer/byte_pacer.hpp"

#include <algorithm>
#include <cmath>

namespace nps::virtual_printer {

namespace {
// Burst after an idle spell: 4 ms of the link, at least a short line.
constexpr double kBurstSeconds = 0.004;
constexpr double kMinBurstBytes = 16;
// Under saturation, read every half millisecond of the link (at least a byte).
constexpr double kChunkSeconds = 0.0005;
}  // namespace

BytePacer::BytePacer(unsigned baud, double now_s)
    : bytes_per_second_(baud / 10.0),
      capacity_bytes_(std::max(kMinBurstBytes, bytes_per_second_ * kBurstSeconds)),
      chunk_bytes_(std::clamp(bytes_per_second_ * kChunkSeconds, 1.0, capacity_bytes_)),
      tokens_(capacity_bytes_),
      last_refill_s_(now_s) {}

void BytePacer::wake(double now_s) {
  idle_ = false;
  tokens_ = 0;
  last_refill_s_ = now_s;
}

void BytePacer::refill(double now_s) {
  if (idle_) return;
  if (now_s > last_refill_s_) {
    tokens_ = std::min(capacity_bytes_, tokens_ + (now_s - last_refill_s_) * bytes_per_second_);
    last_refill_s_ = now_s;
  }
}

std::size_t BytePacer::allowance(double now_s) {
  refill(now_s);
  return static_cast<std::size_t>(std::floor(tokens_));
}

void BytePacer::consume(std::size_t bytes) { tokens_ -= static_cast<double>(bytes); }

double BytePacer::next_read_s() const {
  const double missing = std::max(0.0, chunk_bytes_ - tokens_);
  return last_refill_s_ + missing / bytes_per_second_;
}

}  // namespace nps::virtual_printer
