// nps_virtual_printer: a virtual Marlin printer on a pseudo-terminal for the driver's tests, bench and demo.
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cstdio>
#include <exception>

#include "virtual_printer/printer_options.hpp"
#include "virtual_printer/virtual_printer.hpp"

int main(int argc, char** argv) {
  namespace vp = nps::virtual_printer;
  std::optional<vp::PrinterOptions> options;
  try {
    options = vp::parse_printer_options(argc, argv);
  } catch (const vp::OptionError& e) {
    std::fprintf(stderr, "nps_virtual_printer: %s\n\n%s", e.what(), vp::printer_usage());
    return 2;
  }
  if (!options) {
    std::fputs(vp::printer_usage(), stdout);
    return 0;
  }
  // SIGINT and SIGTERM arrive as a readable descriptor, so the loop ends cleanly between events.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  sigprocmask(SIG_BLOCK, &stop_signals, nullptr);
  signal(SIGPIPE, SIG_IGN);
  const int stop_fd = signalfd(-1, &stop_signals, SFD_CLOEXEC);
  if (stop_fd < 0) {
    std::perror("nps_virtual_printer: signalfd");
    return 1;
  }
  try {
    vp::VirtualPrinter printer(*options);
    printer.run(stop_fd);
    printer.finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nps_virtual_printer: %s\n", e.what());
    return 1;
  }
  return 0;
}
