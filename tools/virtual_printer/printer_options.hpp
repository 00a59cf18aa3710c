// PrinterOptions: the command line of nps_virtual_printer, checked.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "virtual_printer/marlin_model.hpp"

namespace nps::virtual_printer {

struct PrinterOptions {
  std::string link_path;
  unsigned baud = 250000;
  std::string log_path;
  std::string stats_path;
  MarlinModelOptions model;
  double reconnect_after_s = 1.0;
};

// A command line that cannot be used; what() names the option, the value and what is allowed.
struct OptionError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Returns nullopt when --help was asked for. Throws OptionError.
std::optional<PrinterOptions> parse_printer_options(int argc, char** argv);
const char* printer_usage();

}  // namespace nps::virtual_printer
