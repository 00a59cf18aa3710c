// BytePacer: how many bytes the printer may read now so it never reads faster than its UART would.
#pragma once

#include <cstddef>

namespace nps::virtual_printer {

// A token bucket filled at baud/10 bytes per second (8N1: ten bits a byte) while bytes are on the
// wire. Once the host's bytes are all read the wire is idle and the bucket empties: a line written
// after a quiet spell takes its full wire time again, as on a UART (a host that waits for each ok
// must not get its next line for free).
class BytePacer {
 public:
  BytePacer(unsigned baud, double now_s);

  // Bytes that may be read at 'now_s'.
  std::size_t allowance(double now_s);
  void consume(std::size_t bytes);
  // When it is worth reading again after the allowance ran out: once a useful chunk has built up,
  // so a saturated link is read in chunks rather than byte by byte.
  double next_read_s() const;
  // Everything written so far is read: the wire is idle until wake().
  void go_idle() { idle_ = true; }
  // The host wrote again at 'now_s': its first byte starts on the wire now.
  void wake(double now_s);
  bool idle() const { return idle_; }
  double bytes_per_second() const { return bytes_per_second_; }

 private:
  void refill(double now_s);

  double bytes_per_second_;
  double capacity_bytes_;
  double chunk_bytes_;
  double tokens_;
  double last_refill_s_;
  bool idle_ = false;
};

}  // namespace nps::virtual_printer
