// PrinterStatistics: what the virtual printer counted, written as JSON when it exits.
#pragma once

#include <cstdint>
#include <string>

namespace nps::virtual_printer {

struct PrinterStatistics {
  std::uint64_t lines_executed = 0;       // commands run (and logged), M110 and M112 included
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t oks_sent = 0;
  std::uint64_t duplicates_refused = 0;   // numbered lines already executed, refused
  std::uint64_t out_of_order_refused = 0; // numbered lines past the next one, refused
  std::uint64_t checksum_errors = 0;      // real mismatches and missing checksums (not injected)
  std::uint64_t injected_checksum_errors = 0;
  std::uint64_t injected_lost_oks = 0;
  std::uint64_t injected_busy_periods = 0;
  std::uint64_t injected_disconnects = 0;
  std::uint64_t rx_overflow_bytes = 0;  // bytes lost because the RX ring was full
  std::uint64_t rx_flushed_bytes = 0;   // bytes dropped by the flush after a refused line
  std::uint64_t most_queued = 0;        // the fullest the command queue got
  std::uint64_t most_ring_bytes = 0;    // the fullest the RX ring got
  std::uint64_t numbered_lines_executed = 0;  // job lines (numbered, M110 aside)
  double first_numbered_s = -1;  // when the first and the last of them started executing (monotonic)
  double last_numbered_s = -1;
  bool halted = false;

  std::string to_json(double seconds) const;
};

// Writes 'statistics' to 'path'; throws std::runtime_error naming the path on failure.
void write_statistics(const std::string& path, const PrinterStatistics& statistics, double seconds);

}  // namespace nps::virtual_printer
