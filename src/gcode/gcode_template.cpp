// Start/end G-code templates: {option_key} placeholders replaced by the option's value.
#include <string>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/config/option_table.hpp"
#include "nonplanar_slicer/gcode/gcode_generator.hpp"

namespace nps {

namespace {

int line_of(const std::string& text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

}  // namespace

std::string fill_gcode_template(const std::string& text, const PrintConfig& config,
                                const std::string& template_name) {
  std::string filled;
  std::size_t cursor = 0;
  while (cursor < text.size()) {
    const std::size_t open = text.find('{', cursor);
    if (open == std::string::npos) break;
    filled += text.substr(cursor, open - cursor);
    const std::size_t close = text.find('}', open);
    const std::size_t newline = text.find('\n', open);
    const std::string where = template_name + " line " + std::to_string(line_of(text, open));
    if (close == std::string::npos || (newline != std::string::npos && newline < close)) {
      throw InputError(where + ": placeholder '{' is not closed by '}' on the same line");
    }
    const std::string key = text.substr(open + 1, close - open - 1);
    const auto value = format_option(config, key);
    // A template that printed another template, or multi-line text, would make no sense here.
    if (!value || key == "start_gcode" || key == "end_gcode") {
      const std::string suggestion = closest_option_key(key);
      throw InputError(where + ": unknown placeholder '{" + key + "}'" +
                       (suggestion.empty() ? std::string("; use an option key like "
                                                         "{first_layer_temperature_c}")
                                           : " (did you mean '{" + suggestion + "}'?)"));
    }
    filled += *value;
    cursor = close + 1;
  }
  if (cursor < text.size()) filled += text.substr(cursor);
  return filled;
}

}  // namespace nps
