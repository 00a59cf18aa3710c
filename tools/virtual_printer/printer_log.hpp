// PrinterLog: the file of executed commands, one per line, flushed so tests can read it live.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace nps::virtual_printer {

class PrinterLog {
 public:
  // An empty 'path' logs nothing. Throws std::runtime_error naming the path if it cannot be written.
  explicit PrinterLog(const std::string& path);
  ~PrinterLog();
  PrinterLog(const PrinterLog&) = delete;
  PrinterLog& operator=(const PrinterLog&) = delete;

  void executed(std::string_view command);

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace nps::virtual_printer
