// PtyLink: the printer's end of a pseudo-terminal, reachable by hosts through a symlink at a fixed path.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace nps::virtual_printer {

// Owns the pty master (the printer side) and keeps a slave descriptor open itself, so the master
// never sees a hang-up while no host is connected. Output the host has not read yet waits in a
// buffer of our own instead of blocking the printer.
class PtyLink {
 public:
  explicit PtyLink(std::string link_path);
  ~PtyLink();
  PtyLink(const PtyLink&) = delete;
  PtyLink& operator=(const PtyLink&) = delete;

  // Opens a new pty in raw mode and points 'link_path' at its slave (replacing an old link
  // atomically). Throws std::runtime_error naming the path and the system error.
  void open();
  // Closes the pty (the host's descriptor then reports EIO / hang-up) and removes the link.
  void close();
  bool is_open() const { return master_fd_ >= 0; }
  int master_fd() const { return master_fd_; }
  const std::string& link_path() const { return link_path_; }
  const std::string& slave_path() const { return slave_path_; }

  // Reads at most 'max_bytes' that have arrived; "" when none (never blocks).
  std::string read_available(std::size_t max_bytes);
  // Queues 'bytes' for the host and writes as much as the pty takes now.
  void send(std::string_view bytes);
  // Writes more of the queued output; call when the master is writable.
  void flush();
  bool has_pending_output() const { return !pending_output_.empty(); }

 private:
  void remove_link_if_ours();

  std::string link_path_;
  std::string slave_path_;
  int master_fd_ = -1;
  int slave_fd_ = -1;
  std::string pending_output_;
};

}  // namespace nps::virtual_printer
