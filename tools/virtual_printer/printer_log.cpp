// PrinterLog: writes and flushes each executed command.
#include "virtual_printer/printer_log.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace nps::virtual_printer {

PrinterLog::PrinterLog(const std::string& path) {
  if (path.empty()) return;
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write the log " + path + ": " + std::strerror(errno));
}

PrinterLog::~PrinterLog() {
  if (file_) std::fclose(file_);
}

void PrinterLog::executed(std::string_view command) {
  if (!file_) return;
  std::fwrite(command.data(), 1, command.size(), file_);
  std::fputc('\n', file_);
  std::fflush(file_);  // a test reads the log while the printer runs
}

}  // namespace nps::virtual_printer
