// BytePacer: how many bytes the printer may read now so it never reads faster than its UART would.
#pragma once

#include <cstddef>

namespace nps::virtual_printer {

// A token bucket filled at baud/10 bytes per second (8N1: ten bits a byte). Its small capacity is
// the only burst allowed after a quiet spell, so over any window the rate stays at baud/10 plus a
// few milliseconds' worth; under a steady stream it reads exactly at the link's rate.
class BytePacer {
 public:
  BytePacer(unsigned baud, double now_s);

  // Bytes that may be read at 'now_s'.
  std::size_t allowance(double now_s);
  void consume(std::size_t bytes);
  // When it is worth reading again after the allowance ran out: once a useful chunk has built up,
  // so a saturated link is read in chunks rather than byte by byte.
  double next_read_s() const;
  double bytes_per_second() const { return bytes_per_second_; }

 private:
  void refill(double now_s);

  double bytes_per_second_;
  double capacity_bytes_;
  double chunk_bytes_;
  double tokens_;
  double last_refill_s_;
};

}  // namespace nps::virtual_printer
