// What one line from a Marlin printer says: ok, resend request, busy, start, halt, error, temperatures.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace nps::driver {

// Temperatures in degrees Celsius as a report gives them.
struct Temperatures {
  double hotend = 0, hotend_target = 0, bed = 0, bed_target = 0;
  bool has_bed = false;
  bool has_hotend_target = false;  // " T:150.2 E:0 W:?" (M109 waiting) gives no target
  bool has_bed_target = false;
};

struct PrinterReply {
  bool ok = false;                           // an acknowledgement
  std::optional<std::uint32_t> ok_line;      // ADVANCED_OK's N
  std::optional<std::uint32_t> ok_queue_free;  // ADVANCED_OK's B: free command queue slots
  std::optional<std::uint32_t> resend_line;  // any resend spelling
  bool busy = false;                         // keep-alive
  bool start = false;                        // the printer (re)started
  bool halted = false;                       // kill() / "Printer halted"
  std::optional<std::string> error;          // text after "Error:" (not for the halted one)
  std::optional<Temperatures> temperatures;
  std::optional<std::string> echo;  // text after "echo:" (informational)
  std::optional<std::string> firmware_name;  // M115's "FIRMWARE_NAME:<name> SOURCE_CODE_URL:..."
  std::optional<std::string> capability;     // M115's "Cap:<NAME>:<0|1>": the name ...
  bool capability_enabled = false;           // ... and whether it is on
};

// Parses one line the printer sent (line feed and carriage return allowed). Resend requests are
// understood as "Resend: 42", "Resend:42", "resend 42", "rs 42" and "rs N42"; temperatures as
// "T:150.2 /210.0 B:59.0 /60.0 @:64 B@:0", " T:150.2 E:0 W:?" and after "ok "; M115's
// "FIRMWARE_NAME:..." and "Cap:NAME:1" lines.
PrinterReply parse_printer_reply(std::string_view line);

}  // namespace nps::driver
