// PtyLink: opening, linking, reading and writing the printer's pseudo-terminal.
#include "virtual_printer/pty_link.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace nps::virtual_printer {

namespace {

// Output beyond this, unread by the host, is dropped as a UART with nobody listening would.
constexpr std::size_t kMaxPendingOutputBytes = 1 << 20;

std::runtime_error system_error(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

void make_raw(int fd, const std::string& name) {
  termios settings{};
  if (tcgetattr(fd, &settings) != 0) throw system_error("cannot read the terminal settings of " + name);
  cfmakeraw(&settings);  // no echo, no line editing, no CR/LF translation: bytes pass untouched
  settings.c_cflag |= CLOCAL | CREAD;
  if (tcsetattr(fd, TCSANOW, &settings) != 0) throw system_error("cannot set raw mode on " + name);
}

}  // namespace

PtyLink::PtyLink(std::string link_path) : link_path_(std::move(link_path)) {}

PtyLink::~PtyLink() { close(); }

void PtyLink::open() {
  close();
  const int master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master < 0) throw system_error("cannot open a pseudo-terminal");
  if (grantpt(master) != 0 || unlockpt(master) != 0) {
    const auto error = system_error("cannot unlock the pseudo-terminal");
    ::close(master);
    throw error;
  }
  const char* name = ptsname(master);
  if (!name) {
    const auto error = system_error("cannot name the pseudo-terminal's slave");
    ::close(master);
    throw error;
  }
  const std::string slave_path = name;
  const int slave = ::open(slave_path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (slave < 0) {
    const auto error = system_error("cannot open " + slave_path);
    ::close(master);
    throw error;
  }
  try {
    make_raw(slave, slave_path);
    // A symlink under a temporary name renamed over the old one: a host never sees the path missing
    // or pointing half-way.
    const std::string temporary = link_path_ + ".new" + std::to_string(getpid());
    ::unlink(temporary.c_str());
    if (symlink(slave_path.c_str(), temporary.c_str()) != 0) {
      throw system_error("cannot create the link " + link_path_ + " (as " + temporary + ")");
    }
    if (rename(temporary.c_str(), link_path_.c_str()) != 0) {
      const auto error = system_error("cannot put the link at " + link_path_);
      ::unlink(temporary.c_str());
      throw error;
    }
  } catch (...) {
    ::close(slave);
    ::close(master);
    throw;
  }
  master_fd_ = master;
  slave_fd_ = slave;
  slave_path_ = slave_path;
}

void PtyLink::close() {
  if (master_fd_ < 0) return;
  remove_link_if_ours();
  ::close(slave_fd_);
  ::close(master_fd_);
  master_fd_ = slave_fd_ = -1;
  pending_output_.clear();
}

void PtyLink::remove_link_if_ours() {
  // Only a link that still points at our slave: someone may have put another printer there.
  char target[4096];
  const ssize_t length = readlink(link_path_.c_str(), target, sizeof target - 1);
  if (length < 0) return;
  target[length] = '\0';
  if (slave_path_ == target) ::unlink(link_path_.c_str());
}

std::string PtyLink::read_available(std::size_t max_bytes) {
  if (master_fd_ < 0 || max_bytes == 0) return "";
  std::string bytes(max_bytes, '\0');
  const ssize_t n = ::read(master_fd_, bytes.data(), bytes.size());
  if (n <= 0) return "";  // EAGAIN; EIO cannot happen while we hold the slave open
  bytes.resize(static_cast<std::size_t>(n));
  return bytes;
}

void PtyLink::send(std::string_view bytes) {
  if (master_fd_ < 0) return;  // disconnected: what the printer says is lost
  if (pending_output_.size() + bytes.size() > kMaxPendingOutputBytes) return;
  pending_output_.append(bytes);
  flush();
}

void PtyLink::flush() {
  while (master_fd_ >= 0 && !pending_output_.empty()) {
    const ssize_t n = ::write(master_fd_, pending_output_.data(), pending_output_.size());
    if (n <= 0) return;  // the host's input buffer is full: try again when writable
    pending_output_.erase(0, static_cast<std::size_t>(n));
  }
}

}  // namespace nps::virtual_printer
