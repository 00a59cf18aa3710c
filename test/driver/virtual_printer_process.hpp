// The virtual printer as a child process and a host's end of its port, for the tests that talk to it by hand.
#pragma once

#include <gtest/gtest.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include <memory>

#include "support/temp_folder.hpp"

namespace nps {
namespace {


// Generous: a loaded machine must not make a correct printer fail.
constexpr double kPatienceS = 5.0;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// "N<n> <command>*<xor of the bytes before '*'>\n", computed here independently of the driver.
std::string numbered(unsigned n, const std::string& command) {
  const std::string text = "N" + std::to_string(n) + " " + command;
  unsigned checksum = 0;
  for (const char c : text) checksum ^= static_cast<unsigned char>(c);
  return text + "*" + std::to_string(checksum) + "\n";
}

bool starts_with(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }
bool is_ok(const std::string& line) { return line == "ok" || starts_with(line, "ok "); }

std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream file(path);
  for (std::string line; std::getline(file, line);) lines.push_back(line);
  return lines;
}

std::string read_text(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += "  " + line + "\n";
  return text;
}

// The host's end of the printer's port, opened through the link in raw mode.
class PrinterPort {
 public:
  explicit PrinterPort(const std::string& link) {
    fd_ = ::open(link.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) return;
    termios settings{};
    tcgetattr(fd_, &settings);
    cfmakeraw(&settings);
    tcsetattr(fd_, TCSANOW, &settings);
  }
  ~PrinterPort() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool is_open() const { return fd_ >= 0; }
  bool disconnected() const { return disconnected_; }

  void send(const std::string& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n > 0) done += static_cast<std::size_t>(n);
      else if (errno == EAGAIN) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      else return;
    }
  }

  // Reads reply lines until one satisfies 'stop' (included), the port goes away, or 'timeout_s'.
  std::vector<std::string> read_until(const std::function<bool(const std::string&)>& stop, double timeout_s = kPatienceS) {
    std::vector<std::string> lines;
    const double deadline = now_s() + timeout_s;
    while (!disconnected_) {
      while (true) {
        const auto newline = partial_.find('\n');
        if (newline == std::string::npos) break;
        lines.push_back(partial_.substr(0, newline));
        partial_.erase(0, newline + 1);
        if (stop(lines.back())) return lines;
      }
      const double left = deadline - now_s();
      if (left <= 0) break;
      pollfd pfd{fd_, POLLIN, 0};
      if (poll(&pfd, 1, static_cast<int>(left * 1000) + 1) <= 0) continue;
      char buffer[4096];
      const ssize_t n = ::read(fd_, buffer, sizeof buffer);
      if (n > 0) partial_.append(buffer, static_cast<std::size_t>(n));
      else if (n == 0 || (errno != EAGAIN && errno != EINTR)) disconnected_ = true;  // EIO: the pty is gone
    }
    return lines;
  }
  // Everything that arrives within 'seconds'.
  std::vector<std::string> read_for(double seconds) {
    return read_until([](const std::string&) { return false; }, seconds);
  }
  std::vector<std::string> read_until_ok(double timeout_s = kPatienceS) { return read_until(is_ok, timeout_s); }

 private:
  int fd_ = -1;
  std::string partial_;
  bool disconnected_ = false;
};

// The program as a child process, with its link, log and statistics in a temporary folder.
class VirtualPrinterProcess {
 public:
  explicit VirtualPrinterProcess(const std::vector<std::string>& options = {}) {
    link = folder_.file("printer");
    log = folder_.file("printer.log");
    stats = folder_.file("stats.json");
    std::vector<std::string> arguments = {NPS_VIRTUAL_PRINTER, "--link", link, "--log", log, "--stats", stats};
    arguments.insert(arguments.end(), options.begin(), options.end());
    int out[2];
    if (pipe2(out, O_CLOEXEC) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      std::vector<char*> argv;
      for (std::string& a : arguments) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    ::close(out[1]);
    stdout_fd_ = out[0];
    ready_line_ = read_stdout_line();
  }
  ~VirtualPrinterProcess() {
    if (pid_ > 0) terminate();
    if (stdout_fd_ >= 0) ::close(stdout_fd_);
  }

  const std::string& ready_line() const { return ready_line_; }
  // SIGTERM, then the exit code (-1 if it did not exit normally).
  int terminate() {
    if (pid_ <= 0) return -1;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // Waits until the log holds at least 'count' lines (it is flushed line by line).
  std::vector<std::string> wait_for_log_lines(std::size_t count) const {
    const double deadline = now_s() + kPatienceS;
    std::vector<std::string> lines = read_lines(log);
    while (lines.size() < count && now_s() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      lines = read_lines(log);
    }
    return lines;
  }

  std::string link, log, stats;

 private:
  std::string read_stdout_line() {
    std::string line;
    const double deadline = now_s() + kPatienceS;
    while (now_s() < deadline) {
      pollfd pfd{stdout_fd_, POLLIN, 0};
      if (poll(&pfd, 1, 100) <= 0) continue;
      char c;
      if (::read(stdout_fd_, &c, 1) != 1) break;
      if (c == '\n') return line;
      line.push_back(c);
    }
    return line;
  }

  testing::TempFolder folder_;
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::string ready_line_;
};

// A printer and a port on it, the numbering reset with M110 N0 as the driver does.
class VirtualPrinter : public ::testing::Test {
 protected:
  std::unique_ptr<VirtualPrinterProcess> printer;
  std::unique_ptr<PrinterPort> port;

  void start(const std::vector<std::string>& options = {}) {
    printer = std::make_unique<VirtualPrinterProcess>(options);
    ASSERT_EQ(printer->ready_line(), "ready " + printer->link);
    port = std::make_unique<PrinterPort>(printer->link);
    ASSERT_TRUE(port->is_open()) << "cannot open " << printer->link;
    port->send("M110 N0\n");
    const auto greeting = port->read_until_ok();
    ASSERT_FALSE(greeting.empty());
    ASSERT_TRUE(is_ok(greeting.back())) << joined(greeting);
  }
  // Sends 'command' as line 'n' and returns the replies up to and including its ok.
  std::vector<std::string> send_line(unsigned n, const std::string& command) {
    port->send(numbered(n, command));
    return port->read_until_ok();
  }
};

}  // namespace
}  // namespace nps
