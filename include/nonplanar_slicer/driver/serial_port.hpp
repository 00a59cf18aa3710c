// A serial device (or pseudo-terminal) in raw 8N1 mode at any baud rate, with timeouts and disconnect detection.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace nps::driver {

// The device went away (USB cable pulled, pseudo-terminal closed): reopen it to go on.
class SerialDisconnected : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Raw 8N1, no flow control, no modem control; standard rates through cfsetspeed, others such as
// 250000 through termios2. Not copyable: it owns the file descriptor.
class SerialPort {
 public:
  // Opens 'path' at 'baud'; throws std::runtime_error naming the port and the problem.
  SerialPort(const std::string& path, unsigned baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Waits up to 'timeout_s' for data; returns what arrived ("" on timeout). Throws
  // SerialDisconnected when the device went away (EIO, POLLHUP, read() == 0 on a pty).
  std::string read_some(double timeout_s);
  // Writes all of 'bytes' within 'timeout_s'; throws SerialDisconnected or std::runtime_error.
  void write_all(std::string_view bytes, double timeout_s);
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// Sets 'baud' on the open terminal 'fd' through termios2 (BOTHER); returns "" or the error text.
// Lives in its own file: <asm/termbits.h> cannot be included together with <termios.h>.
std::string set_any_baud_rate(int fd, unsigned baud);

}  // namespace nps::driver
