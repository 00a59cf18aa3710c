// PrinterStatistics: the JSON form.
#include "virtual_printer/printer_statistics.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace nps::virtual_printer {

std::string PrinterStatistics::to_json(double seconds) const {
  std::ostringstream json;
  json << "{\n"
       << "  \"lines_executed\": " << lines_executed << ",\n"
       << "  \"bytes_received\": " << bytes_received << ",\n"
       << "  \"bytes_sent\": " << bytes_sent << ",\n"
       << "  \"oks_sent\": " << oks_sent << ",\n"
       << "  \"duplicates_refused\": " << duplicates_refused << ",\n"
       << "  \"out_of_order_refused\": " << out_of_order_refused << ",\n"
       << "  \"checksum_errors\": " << checksum_errors << ",\n"
       << "  \"faults_injected\": {\"checksum_error\": " << injected_checksum_errors
       << ", \"lost_ok\": " << injected_lost_oks << ", \"busy\": " << injected_busy_periods
       << ", \"disconnect\": " << injected_disconnects << "},\n"
       << "  \"rx_overflow_bytes\": " << rx_overflow_bytes << ",\n"
       << "  \"rx_flushed_bytes\": " << rx_flushed_bytes << ",\n"
       << "  \"most_queued\": " << most_queued << ",\n"
       << "  \"most_ring_bytes\": " << most_ring_bytes << ",\n"
       << "  \"numbered_lines_executed\": " << numbered_lines_executed << ",\n"
       << "  \"numbered_lines_seconds\": " << (numbered_lines_executed > 0 ? last_numbered_s - first_numbered_s : 0.0)
       << ",\n"
       << "  \"halted\": " << (halted ? "true" : "false") << ",\n"
       << "  \"seconds\": " << seconds << "\n"
       << "}\n";
  return json.str();
}

void write_statistics(const std::string& path, const PrinterStatistics& statistics, double seconds) {
  std::ofstream file(path);
  if (!file) throw std::runtime_error("cannot write the statistics " + path + ": " + std::strerror(errno));
  file << statistics.to_json(seconds);
  if (!file.flush()) throw std::runtime_error("cannot write the statistics " + path + ": " + std::strerror(errno));
}

}  // namespace nps::virtual_printer
