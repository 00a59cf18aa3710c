// SerialPort: open and configure a tty, read with a timeout, write everything, notice a vanished device.
#include "nonplanar_slicer/driver/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace nps::driver {

namespace {

speed_t standard_speed(unsigned baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    default: return B0;
  }
}

bool means_device_gone(int error) { return error == EIO || error == ENXIO || error == ENODEV || error == EPIPE; }

int milliseconds(double seconds) {
  return seconds <= 0 ? 0 : static_cast<int>(std::ceil(std::min(seconds, 1e6) * 1000.0));
}

}  // namespace

SerialPort::SerialPort(const std::string& path, unsigned baud) : path_(path) {
  const std::string where = "serial port " + path;
  if (baud == 0) throw std::runtime_error("cannot open " + where + ": baud rate 0 (give a rate such as 250000)");
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error("cannot open " + where + ": " + std::strerror(errno));
  const auto fail = [&](const std::string& what) {
    const std::string reason = what.empty() ? std::strerror(errno) : what;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("cannot configure " + where + ": " + reason);
  };
  termios settings{};
  if (tcgetattr(fd_, &settings) != 0) fail(std::string(std::strerror(errno)) + " (is it a serial device?)");
  cfmakeraw(&settings);
  settings.c_cflag |= CLOCAL | CREAD;  // ignore modem lines: many boards have none
  settings.c_cflag &= ~(CRTSCTS | CSTOPB | PARENB);
  settings.c_iflag &= ~(IXON | IXOFF | IXANY);
  settings.c_cc[VMIN] = 0;
  settings.c_cc[VTIME] = 0;
  const speed_t speed = standard_speed(baud);
  if (speed != B0 && cfsetspeed(&settings, speed) != 0) fail("");
  if (tcsetattr(fd_, TCSANOW, &settings) != 0) fail("");
  if (speed == B0) {
    const std::string problem = set_any_baud_rate(fd_, baud);
    if (!problem.empty()) fail("baud rate " + std::to_string(baud) + " is not supported: " + problem);
  }
  ioctl(fd_, TIOCEXCL);  // a second driver on the same printer would mix both streams
  tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

std::string SerialPort::read_some(double timeout_s) {
  pollfd request{fd_, POLLIN, 0};
  int ready = 0;
  do {
    ready = ::poll(&request, 1, milliseconds(timeout_s));
  } while (ready < 0 && errno == EINTR);
  if (ready < 0) throw std::runtime_error("cannot wait for serial port " + path_ + ": " + std::strerror(errno));
  if (ready == 0) return "";
  if (!(request.revents & POLLIN) && (request.revents & (POLLHUP | POLLERR | POLLNVAL))) {
    throw SerialDisconnected("serial port " + path_ + " went away (hang-up)");
  }
  char buffer[4096];
  const ssize_t count = ::read(fd_, buffer, sizeof buffer);
  if (count > 0) return std::string(buffer, static_cast<std::size_t>(count));
  if (count == 0) throw SerialDisconnected("serial port " + path_ + " went away (end of file)");
  if (errno == EAGAIN || errno == EINTR) return "";
  if (means_device_gone(errno)) {
    throw SerialDisconnected("serial port " + path_ + " went away: " + std::strerror(errno));
  }
  throw std::runtime_error("cannot read serial port " + path_ + ": " + std::strerror(errno));
}

void SerialPort::write_all(std::string_view bytes, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!bytes.empty()) {
    const ssize_t count = ::write(fd_, bytes.data(), bytes.size());
    if (count > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(count));
      continue;
    }
    if (count < 0 && errno == EINTR) continue;
    if (count < 0 && means_device_gone(errno)) {
      throw SerialDisconnected("serial port " + path_ + " went away: " + std::strerror(errno));
    }
    if (count < 0 && errno != EAGAIN) {
      throw std::runtime_error("cannot write to serial port " + path_ + ": " + std::strerror(errno));
    }
    const double left_s = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    pollfd request{fd_, POLLOUT, 0};
    const int ready = left_s > 0 ? ::poll(&request, 1, milliseconds(left_s)) : 0;
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) {
      throw std::runtime_error("cannot write to serial port " + path_ + ": it took no data for " +
                               std::to_string(timeout_s) + " s (" + std::to_string(bytes.size()) +
                               " bytes left)");
    }
    if (request.revents & (POLLHUP | POLLERR | POLLNVAL)) {
      throw SerialDisconnected("serial port " + path_ + " went away (hang-up)");
    }
  }
}

}  // namespace nps::driver
