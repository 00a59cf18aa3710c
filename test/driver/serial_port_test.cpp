// Tests of SerialPort on a real pseudo-terminal: bytes both ways, timeouts, a vanished device, clear errors.
#include "nonplanar_slicer/driver/serial_port.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "nonplanar_slicer/driver/gcode_line.hpp"
#include "nonplanar_slicer/driver/marlin_host.hpp"

namespace nps::driver {
namespace {

// The printer's end of a pseudo-terminal; the port opens the other end by name.
class PseudoTerminal {
 public:
  PseudoTerminal() {
    char name[256] = {};
    int slave = -1;
    if (openpty(&master_, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    slave_fd_ = slave;
    path_ = name;
  }
  ~PseudoTerminal() {
    close_slave();
    close_master();
  }
  // Once the port has it open: the test's own descriptor would keep the device alive.
  void close_slave() {
    if (slave_fd_ >= 0) ::close(slave_fd_);
    slave_fd_ = -1;
  }
  void close_master() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
  }
  const std::string& path() const { return path_; }
  void write(const std::string& bytes) {
    ASSERT_EQ(::write(master_, bytes.data(), bytes.size()), ssize_t(bytes.size()));
  }
  // Reads until 'count' bytes arrived or 'wait_ms' passed without any.
  std::string read(std::size_t count, int wait_ms = 1000) {
    std::string bytes;
    while (bytes.size() < count) {
      pollfd request{master_, POLLIN, 0};
      if (::poll(&request, 1, wait_ms) <= 0) break;
      char buffer[256];
      const ssize_t got = ::read(master_, buffer, sizeof buffer);
      if (got <= 0) break;
      bytes.append(buffer, static_cast<std::size_t>(got));
    }
    return bytes;
  }

 private:
  int master_ = -1;
  int slave_fd_ = -1;
  std::string path_;
};

// Reads from 'port' until 'count' bytes arrived or a read timed out.
std::string read_from(SerialPort& port, std::size_t count) {
  std::string bytes;
  while (bytes.size() < count) {
    const std::string more = port.read_some(1.0);
    if (more.empty()) break;
    bytes += more;
  }
  return bytes;
}

TEST(SerialPort, CarriesBytesBothWaysUnchangedAt250000Baud) {
  PseudoTerminal printer;
  SerialPort port(printer.path(), 250000);
  printer.close_slave();
  // Raw mode: no echo, no CR/LF translation, no line buffering, every byte value passes.
  std::string binary = "ok\r\nN1 G28*18\n";
  for (int byte = 1; byte < 256; ++byte) binary.push_back(static_cast<char>(byte));
  port.write_all(binary, 1.0);
  EXPECT_EQ(printer.read(binary.size()), binary);
  printer.write("start\nok T:20.0 /0.0\r\n");
  EXPECT_EQ(read_from(port, 22), "start\nok T:20.0 /0.0\r\n");
  EXPECT_EQ(printer.read(1, 100), "") << "a raw port does not echo";
}

TEST(SerialPort, StandardRateIsSetOnTheDevice) {
  PseudoTerminal printer;
  SerialPort port(printer.path(), 115200);
  termios settings{};
  ASSERT_EQ(tcgetattr(port.fd(), &settings), 0);
  EXPECT_EQ(cfgetospeed(&settings), B115200);
  EXPECT_EQ(settings.c_lflag & (ECHO | ICANON), 0u);
  EXPECT_EQ(settings.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
}

TEST(SerialPort, ReadReturnsNothingWhenNothingArrives) {
  PseudoTerminal printer;
  SerialPort port(printer.path(), 250000);
  EXPECT_EQ(port.read_some(0.05), "");
  EXPECT_EQ(port.read_some(0), "");
}

TEST(SerialPort, TheOtherEndClosingIsADisconnection) {
  PseudoTerminal printer;
  SerialPort port(printer.path(), 250000);
  printer.close_slave();
  printer.write("ok\n");
  printer.close_master();
  // What arrived before the hang-up may still be read; then the port reports the loss.
  std::string got;
  try {
    for (int i = 0; i < 10; ++i) got += port.read_some(0.5);
    FAIL() << "no SerialDisconnected after the other end closed";
  } catch (const SerialDisconnected& error) {
    EXPECT_NE(std::string(error.what()).find(printer.path()), std::string::npos) << error.what();
  }
  EXPECT_TRUE(got.empty() || got == "ok\n") << got;
  EXPECT_THROW(port.write_all("N2 G1 X1*40\n", 0.5), SerialDisconnected);
}

TEST(SerialPort, AMissingDeviceGivesAnErrorNamingThePort) {
  try {
    SerialPort port("/dev/ttyNPS_no_such_port", 250000);
    FAIL() << "opened a port that does not exist";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "cannot open serial port /dev/ttyNPS_no_such_port: No such file or directory");
  }
}

TEST(SerialPort, AFileThatIsNotATerminalIsRefused) {
  const std::string path = ::testing::TempDir() + "nps_not_a_tty";
  std::ofstream(path) << "x";
  try {
    SerialPort port(path, 250000);
    FAIL() << "a plain file was taken for a serial port";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind("cannot configure serial port " + path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find("is it a serial device?"), std::string::npos) << message;
  }
  std::remove(path.c_str());
}

TEST(SerialPort, BaudRateZeroIsRefused) {
  PseudoTerminal printer;
  EXPECT_THROW(SerialPort(printer.path(), 0), std::runtime_error);
}

// The virtual printer program, started with 'arguments'; stopped (and its log flushed) by stop().
class VirtualPrinterProcess {
 public:
  explicit VirtualPrinterProcess(const std::vector<std::string>& arguments) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      ::close(out[0]);
      ::close(out[1]);
      std::vector<char*> argv{const_cast<char*>(NPS_VIRTUAL_PRINTER)};
      for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    ::close(out[1]);
    stdout_ = fdopen(out[0], "r");
    char line[512] = {};
    if (!stdout_ || !fgets(line, sizeof line, stdout_))
      throw std::runtime_error("the virtual printer did not start");
    ready_line_ = line;
  }
  ~VirtualPrinterProcess() { stop(); }
  void stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int status = 0;
      waitpid(pid_, &status, 0);
      pid_ = -1;
    }
    if (stdout_) fclose(stdout_);
    stdout_ = nullptr;
  }
  const std::string& ready_line() const { return ready_line_; }

 private:
  pid_t pid_ = -1;
  FILE* stdout_ = nullptr;
  std::string ready_line_;
};

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct PrintOutcome {
  HostState state;
  int disconnections = 0;
};

// What a driver does: MarlinHost's output to the port, the port's lines to MarlinHost, and the
// port reopened when it went away.
PrintOutcome print_through_port(MarlinHost& host, const std::string& link,
                                const std::vector<std::string>& job) {
  PrintOutcome outcome;
  std::unique_ptr<SerialPort> port = std::make_unique<SerialPort>(link, 250000);
  double now = seconds_now();
  host.start_job(now);
  for (std::size_t i = 0; i < job.size(); ++i) host.enqueue(job[i], static_cast<std::uint32_t>(i + 1));
  host.end_of_job();
  std::string partial_line;
  const double give_up = now + 120;
  while (host.state() != HostState::Done && now < give_up) {
    now = seconds_now();
    if (!port) {
      try {
        port = std::make_unique<SerialPort>(link, 250000);
        host.on_reconnect(now);
      } catch (const std::runtime_error&) {
        usleep(50000);  // not back yet
      }
      continue;
    }
    try {
      const std::string output = host.take_output(now);
      if (!output.empty()) port->write_all(output, 2.0);
      partial_line += port->read_some(0.01);
    } catch (const SerialDisconnected&) {
      port.reset();
      partial_line.clear();
      host.on_disconnect(now);
      ++outcome.disconnections;
      continue;
    }
    for (std::size_t end; (end = partial_line.find('\n')) != std::string::npos;) {
      host.on_printer_line(partial_line.substr(0, end), seconds_now());
      partial_line.erase(0, end + 1);
    }
  }
  outcome.state = host.state();
  return outcome;
}

// The printer's log without the host's own commands (M110 numbering, M105 polls, M115).
std::vector<std::string> job_lines_of_log(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line != "M105" && line != "M115" && line.rfind("M110", 0) != 0) lines.push_back(line);
  }
  return lines;
}

TEST(SerialPort, HostAndPortPrintEveryLineOnceThroughTheVirtualPrinterDespiteFaultsAndADisconnect) {
  std::vector<std::string> job = {"; a job with comments", "G28", "G92 E0"};
  for (int i = 0; i < 600; ++i) {
    job.push_back("G1 X" + std::to_string(i % 97) + " Y" + std::to_string(i % 89) + " E" + std::to_string(i) +
                  " ; move " + std::to_string(i));
  }
  std::vector<std::string> expected;
  for (const std::string& line : job) {
    if (!strip_gcode_comment(line).empty()) expected.push_back(strip_gcode_comment(line));
  }
  for (const bool advanced : {false, true}) {
    SCOPED_TRACE(advanced ? "advanced ok" : "plain ok");
    const std::string link = ::testing::TempDir() + "nps_serial_port_test_printer";
    const std::string log = ::testing::TempDir() + "nps_serial_port_test.log";
    std::vector<std::string> arguments = {"--link",
                                          link,
                                          "--log",
                                          log,
                                          "--seed",
                                          "5",
                                          "--checksum-error-rate",
                                          "0.02",
                                          "--lost-ok-rate",
                                          "0.02",
                                          "--busy-rate",
                                          "0.003",
                                          "--busy-seconds",
                                          "1.2",
                                          "--busy-interval",
                                          "0.4",
                                          "--disconnect-at-line",
                                          "300",
                                          "--reconnect-after",
                                          "0.5",
                                          "--time-scale",
                                          "0.01"};
    if (advanced) arguments.push_back("--advanced-ok");
    VirtualPrinterProcess printer(arguments);
    ASSERT_EQ(printer.ready_line(), "ready " + link + "\n");
    MarlinHostOptions options;
    options.reply_timeout_s = 1.0;  // over the busy interval, as Marlin's 2 s keep-alive is under 5 s
    MarlinHost host(options);
    const PrintOutcome outcome = print_through_port(host, link, job);
    EXPECT_EQ(outcome.state, HostState::Done) << to_string(outcome.state);
    EXPECT_EQ(outcome.disconnections, 1);
    printer.stop();
    EXPECT_EQ(job_lines_of_log(log), expected) << "the printer must execute every command once, in order";
    std::remove(log.c_str());
  }
}

}  // namespace
}  // namespace nps::driver
