// Tests of SerialPort on a real pseudo-terminal: bytes both ways, timeouts, a vanished device, clear errors.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "nonplanar_slicer/driver/serial_port.hpp"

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
  void write(const std::string& bytes) { ASSERT_EQ(::write(master_, bytes.data(), bytes.size()), ssize_t(bytes.size())); }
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

}  // namespace
}  // namespace nps::driver
