// The printer's input side: Marlin's RX ring of a fixed size, and the emergency parser that spots M112.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

namespace nps::virtual_printer {

// Marlin's serial RX buffer: bytes land in it as the UART receives them, and a byte that finds it
// full is lost. Complete lines leave it only when the command queue takes them.
class ReceiveRing {
 public:
  explicit ReceiveRing(std::size_t capacity) : capacity_(capacity) {}

  // Stores what fits of 'byte'; returns false if it was lost to a full ring.
  bool push(char byte);
  // Takes the oldest complete line (without its '\n' or '\r'); nullopt while none is complete.
  // Empty lines (a "\r\n" pair's second half) are skipped.
  std::optional<std::string> take_line();
  // Drops everything stored, as Marlin does after a refused line; the rest of a line the flush
  // cut short is dropped too when it arrives, so no fragment of it is read as a command of its own.
  // Returns the number of bytes dropped now.
  std::size_t flush();
  // The link went away: a line cut short is dropped, complete lines stay.
  void drop_partial_line();
  std::size_t size() const { return bytes_.size(); }
  std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_;
  std::deque<char> bytes_;
  std::size_t complete_lines_ = 0;
  bool skipping_cut_line_ = false;
};

// True when 'line' is an emergency stop (M112, numbered or not): the emergency parser acts on it
// the moment it is read, without checking its checksum, ahead of everything queued.
bool is_emergency_stop(std::string_view line);

}  // namespace nps::virtual_printer
