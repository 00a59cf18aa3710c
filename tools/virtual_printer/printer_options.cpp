// parse_printer_options: every option of nps_virtual_printer with its allowed values.
#include "virtual_printer/printer_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>

namespace nps::virtual_printer {

namespace {

const char* kUsage =
    "usage: nps_virtual_printer --link PATH [options]\n"
    "\n"
    "A virtual Marlin printer on a pseudo-terminal: PATH becomes a symlink to its port; it prints\n"
    "'ready PATH' and answers like Marlin until SIGINT or SIGTERM.\n"
    "  --link PATH                  where the port appears (a symlink, replaced atomically)\n"
    "  --baud N                     reads at most N/10 bytes per second (default 250000)\n"
    "  --log FILE                   every executed command, one per line, without N and checksum\n"
    "  --stats FILE                 JSON statistics written at exit\n"
    "  --advanced-ok                answer 'ok N<line> P<planner> B<buffer>' instead of 'ok'\n"
    "  --time-scale X               a move takes length / feed rate x X seconds (default 1: real\n"
    "                               time; 0: at once)\n"
    "  --command-seconds S          the firmware's time per command before its ok (parsing and\n"
    "                               planning; about 0.001 for a move on an 8-bit board; default 0)\n"
    "  --rx-buffer N                bytes of the RX ring; more are lost (default 128)\n"
    "  --bufsize N                  commands the queue holds, the executing one included (default 4)\n"
    "  --planner-blocks N           moves the planner holds (default 16)\n"
    "  --seed N                     seed of the random faults (default 1)\n"
    "  --checksum-error-lines L,..  line numbers that arrive garbled once\n"
    "  --checksum-error-rate P      fraction of lines that arrive garbled once (0..1)\n"
    "  --lost-ok-rate P             fraction of executed lines whose ok is never sent (0..1)\n"
    "  --busy-rate P                fraction of lines preceded by a busy period (0..1)\n"
    "  --busy-seconds S             length of a busy period (default 3)\n"
    "  --busy-interval S            'echo:busy: processing' period while a command waits (default 1)\n"
    "  --heat-rate C                degrees per second of M109/M190 heating (default 0: at once)\n"
    "  --home-seconds S             time G28 takes (default 0.2)\n"
    "  --disconnect-at-line N       after executing line N, drop the port\n"
    "  --reconnect-after S          seconds until the port comes back at PATH (default 1)\n"
    "  -h, --help                   this text\n";

OptionError bad_value(const std::string& option, const std::string& value, const std::string& allowed) {
  return OptionError(option + ": '" + value + "' is not allowed; " + allowed);
}

double parse_number(const std::string& option, const std::string& value, double low, double high,
                    const std::string& allowed) {
  errno = 0;
  char* end = nullptr;
  const double number = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || errno != 0 || !std::isfinite(number) || number < low || number > high) {
    throw bad_value(option, value, allowed);
  }
  return number;
}

std::uint64_t parse_whole(const std::string& option, const std::string& value, std::uint64_t low, std::uint64_t high,
                          const std::string& allowed) {
  if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos || value.size() > 19) {
    throw bad_value(option, value, allowed);
  }
  const std::uint64_t number = std::strtoull(value.c_str(), nullptr, 10);
  if (number < low || number > high) throw bad_value(option, value, allowed);
  return number;
}

double parse_probability(const std::string& option, const std::string& value) {
  return parse_number(option, value, 0.0, 1.0, "use a fraction from 0 to 1");
}

double parse_seconds(const std::string& option, const std::string& value, bool zero_allowed) {
  const double seconds = parse_number(option, value, 0.0, 1e6, zero_allowed ? "use seconds from 0 to 1000000"
                                                                          : "use seconds above 0, up to 1000000");
  if (!zero_allowed && seconds <= 0) throw bad_value(option, value, "use seconds above 0, up to 1000000");
  return seconds;
}

std::vector<std::uint32_t> parse_line_list(const std::string& option, const std::string& value) {
  const std::string allowed = "use line numbers from 1 to 4294967295 separated by commas, e.g. 10,200";
  std::vector<std::uint32_t> lines;
  std::stringstream items(value);
  std::string item;
  while (std::getline(items, item, ',')) lines.push_back(static_cast<std::uint32_t>(parse_whole(option, item, 1, UINT32_MAX, allowed)));
  if (lines.empty() || value.back() == ',') throw bad_value(option, value, allowed);
  return lines;
}

}  // namespace

const char* printer_usage() { return kUsage; }

std::optional<PrinterOptions> parse_printer_options(int argc, char** argv) {
  PrinterOptions o;
  using Setter = std::function<void(const std::string& option, const std::string& value)>;
  const std::map<std::string, Setter> with_value = {
      {"--link", [&](auto&, auto& v) { o.link_path = v; }},
      {"--baud", [&](auto& n, auto& v) { o.baud = static_cast<unsigned>(parse_whole(n, v, 50, 100000000, "use a whole number of bits per second from 50 to 100000000")); }},
      {"--log", [&](auto&, auto& v) { o.log_path = v; }},
      {"--stats", [&](auto&, auto& v) { o.stats_path = v; }},
      {"--seed", [&](auto& n, auto& v) { o.model.faults.seed = parse_whole(n, v, 0, UINT64_MAX, "use a whole number of at least 0"); }},
      {"--checksum-error-lines", [&](auto& n, auto& v) { o.model.faults.checksum_error_lines = parse_line_list(n, v); }},
      {"--checksum-error-rate", [&](auto& n, auto& v) { o.model.faults.checksum_error_rate = parse_probability(n, v); }},
      {"--lost-ok-rate", [&](auto& n, auto& v) { o.model.faults.lost_ok_rate = parse_probability(n, v); }},
      {"--busy-rate", [&](auto& n, auto& v) { o.model.faults.busy_rate = parse_probability(n, v); }},
      {"--busy-seconds", [&](auto& n, auto& v) { o.model.busy_seconds = parse_seconds(n, v, true); }},
      {"--busy-interval", [&](auto& n, auto& v) { o.model.machine.busy_interval_s = parse_seconds(n, v, false); }},
      {"--heat-rate", [&](auto& n, auto& v) { o.model.machine.heat_rate_c_per_s = parse_number(n, v, 0.0, 1e6, "use degrees per second from 0 (at once) to 1000000"); }},
      {"--home-seconds", [&](auto& n, auto& v) { o.model.machine.home_seconds = parse_seconds(n, v, true); }},
      {"--disconnect-at-line", [&](auto& n, auto& v) { o.model.disconnect_at_line = static_cast<std::uint32_t>(parse_whole(n, v, 1, UINT32_MAX, "use a line number from 1 to 4294967295")); }},
      {"--time-scale", [&](auto& n, auto& v) { o.model.machine.time_scale = parse_number(n, v, 0.0, 1e6, "use a factor from 0 (moves take no time) to 1000000; 1 is real time"); }},
      {"--command-seconds", [&](auto& n, auto& v) { o.model.command_seconds = parse_seconds(n, v, true); }},
      {"--rx-buffer", [&](auto& n, auto& v) { o.model.rx_buffer_bytes = parse_whole(n, v, 8, 1 << 20, "use a whole number of bytes from 8 to 1048576"); }},
      {"--bufsize", [&](auto& n, auto& v) { o.model.command_buffer = parse_whole(n, v, 1, 1024, "use a whole number of commands from 1 to 1024"); }},
      {"--planner-blocks", [&](auto& n, auto& v) { o.model.machine.planner_blocks = parse_whole(n, v, 1, 1024, "use a whole number of moves from 1 to 1024"); }},
      {"--reconnect-after", [&](auto& n, auto& v) { o.reconnect_after_s = parse_seconds(n, v, true); }},
  };
  for (int i = 1; i < argc; ++i) {
    std::string option = argv[i];
    // roslaunch appends __name:=... and __log:=... to every node it starts: not ours to judge.
    if (option.rfind("__", 0) == 0 && option.find(":=") != std::string::npos) continue;
    if (option == "-h" || option == "--help") return std::nullopt;
    if (option == "--advanced-ok") {
      o.model.advanced_ok = true;
      continue;
    }
    std::optional<std::string> value;
    if (const auto eq = option.find('='); eq != std::string::npos && option.rfind("--", 0) == 0) {
      value = option.substr(eq + 1);
      option = option.substr(0, eq);
    }
    const auto setter = with_value.find(option);
    if (setter == with_value.end()) {
      throw OptionError("unknown option '" + option + "' (--help lists the options)");
    }
    if (!value) {
      if (i + 1 >= argc) throw OptionError(option + " needs a value");
      value = argv[++i];
    }
    setter->second(option, *value);
  }
  if (o.link_path.empty()) throw OptionError("--link PATH is required: where the printer's port appears");
  return o;
}

}  // namespace nps::virtual_printer
