// Baud rates termios has no constant for (250000 is common on 3D printers), set through termios2.
// Kept apart from serial_port.cpp: <asm/termbits.h> redefines what <termios.h> declares.
#include <asm/termbits.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace nps::driver {

std::string set_any_baud_rate(int fd, unsigned baud) {
  struct termios2 settings {};
  if (ioctl(fd, TCGETS2, &settings) != 0) return std::strerror(errno);
  settings.c_cflag &= ~CBAUD;
  settings.c_cflag |= BOTHER;
  settings.c_ispeed = baud;
  settings.c_ospeed = baud;
  // The input rate follows the output rate.
  settings.c_cflag &= ~(CBAUD << IBSHIFT);
  settings.c_cflag |= BOTHER << IBSHIFT;
  if (ioctl(fd, TCSETS2, &settings) != 0) return std::strerror(errno);
  return "";
}

}  // namespace nps::driver
