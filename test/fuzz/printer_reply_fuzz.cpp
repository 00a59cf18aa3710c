// libFuzzer target: the driver's parser of Marlin replies on arbitrary lines.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/fuzz_check.hpp"
#include "nonplanar_slicer/driver/printer_reply.hpp"

namespace {

bool same_temperatures(const std::optional<nps::driver::Temperatures>& a,
                       const std::optional<nps::driver::Temperatures>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  // Compared as text so a NaN reading ("T:nan") equals itself.
  const auto text = [](const nps::driver::Temperatures& t) {
    return std::to_string(t.hotend) + std::to_string(t.hotend_target) + std::to_string(t.bed) +
           std::to_string(t.bed_target) + std::to_string(t.has_bed) + std::to_string(t.has_hotend_target) +
           std::to_string(t.has_bed_target);
  };
  return text(*a) == text(*b);
}

bool same_reply(const nps::driver::PrinterReply& a, const nps::driver::PrinterReply& b) {
  return a.ok == b.ok && a.ok_line == b.ok_line && a.resend_line == b.resend_line && a.busy == b.busy &&
         a.start == b.start && a.halted == b.halted && a.error == b.error && a.echo == b.echo &&
         same_temperatures(a.temperatures, b.temperatures);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  const nps::driver::PrinterReply reply = nps::driver::parse_printer_reply(line);
  // The serial reader hands lines over with or without their "\r\n": both must mean the same.
  const nps::driver::PrinterReply terminated = nps::driver::parse_printer_reply(std::string(line) + "\r\n");
  nps::fuzz::require(same_reply(reply, terminated), "a line means the same with or without its line end");
  // One line is one kind of message; an ok that is also a resend request would be answered twice.
  nps::fuzz::require(!(reply.ok && reply.resend_line), "an ok is never also a resend request");
  return 0;
}
