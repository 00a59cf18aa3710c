// libFuzzer target: the G-code reader (used by the CLI, the time estimate and the driver).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_check.hpp"
#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nps::ParsedGcode parsed = nps::read_gcode_text(text, "fuzz.gcode");
    // The time estimate and the printed-height map compute with these numbers: a reader that
    // lets an infinity or a NaN through poisons every estimate after it.
    for (const nps::GcodeMove& move : parsed.moves) {
      nps::fuzz::require(move.from.allFinite() && move.to.allFinite(), "move positions are finite");
      nps::fuzz::require(std::isfinite(move.e_from) && std::isfinite(move.e_to), "filament positions are finite");
      nps::fuzz::require(std::isfinite(move.feedrate_mm_s) && move.feedrate_mm_s > 0, "feedrates are finite and positive");
    }
    nps::fuzz::require(parsed.end_position.allFinite(), "the end position is finite");
    std::size_t previous = 0;
    for (const nps::GcodeCommand& command : parsed.commands) {
      nps::fuzz::require(command.move_index >= previous && command.move_index <= parsed.moves.size(),
                         "commands stay in order with the moves");
      previous = command.move_index;
    }
  } catch (const nps::InputError&) {
  }
  return 0;
}
