// parse_printer_reply: Marlin's replies, in the spellings Marlin versions and forks use.
#include "nonplanar_slicer/driver/printer_reply.hpp"

#include "nonplanar_slicer/common/text.hpp"

#include <cctype>
#include <charconv>
#include <cstdlib>
#include <vector>

namespace nps::driver {

namespace {

bool starts_with_no_case(std::string_view text, std::string_view prefix) {
  if (text.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[i])) !=
        std::tolower(static_cast<unsigned char>(prefix[i])))
      return false;
  }
  return true;
}

bool contains_no_case(std::string_view text, std::string_view part) {
  for (std::size_t i = 0; i + part.size() <= text.size(); ++i) {
    if (starts_with_no_case(text.substr(i), part)) return true;
  }
  return false;
}

std::optional<std::uint32_t> parse_line_number(std::string_view text) {
  text = trim_space(text);
  if (!text.empty() && (text.front() == 'N' || text.front() == 'n')) text.remove_prefix(1);
  std::uint32_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end == text.data()) return std::nullopt;
  return value;
}

// "Resend: 42", "Resend:42", "resend 42", "rs 42", "rs N42" (the word must stand alone).
std::optional<std::uint32_t> parse_resend(std::string_view line) {
  std::string_view rest;
  if (starts_with_no_case(line, "resend")) {
    rest = line.substr(6);
  } else if (starts_with_no_case(line, "rs") && line.size() > 2 && (line[2] == ' ' || line[2] == ':')) {
    rest = line.substr(2);
  } else {
    return std::nullopt;
  }
  rest = trim_space(rest);
  if (!rest.empty() && rest.front() == ':') rest.remove_prefix(1);
  return parse_line_number(rest);
}

std::optional<double> parse_number(std::string_view text) {
  if (text.empty()) return std::nullopt;
  const std::string copy(text);
  char* end = nullptr;
  const double value = std::strtod(copy.c_str(), &end);
  if (end == copy.c_str()) return std::nullopt;
  return value;
}

std::vector<std::string_view> split_words(std::string_view text) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && text[i] == ' ') ++i;
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ') ++i;
    if (i > start) words.push_back(text.substr(start, i - start));
  }
  return words;
}

// Reads "<value>" and an optional "/<target>" that follows, in the same word or the next one.
void read_reading(const std::vector<std::string_view>& words, std::size_t& i, std::string_view value_text,
                  double& value, double& target, bool& has_target) {
  std::string_view target_text;
  const auto slash = value_text.find('/');
  if (slash != std::string_view::npos) {
    target_text = value_text.substr(slash + 1);
    value_text = value_text.substr(0, slash);
  } else if (i + 1 < words.size() && words[i + 1].front() == '/') {
    target_text = words[++i].substr(1);
  }
  if (const auto parsed = parse_number(value_text)) value = *parsed;
  if (const auto parsed = parse_number(target_text)) {
    target = *parsed;
    has_target = true;
  }
}

// A report holds "T:<hotend>" (the active extruder) and maybe "B:<bed>", each with "/<target>".
std::optional<Temperatures> parse_temperatures(std::string_view text) {
  const std::vector<std::string_view> words = split_words(text);
  Temperatures temperatures;
  bool has_hotend = false;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string_view word = words[i];
    if (word.size() > 2 && word.substr(0, 2) == "T:" && parse_number(word.substr(2))) {
      if (has_hotend) continue;  // a second T: would be another extruder's
      has_hotend = true;
      read_reading(words, i, word.substr(2), temperatures.hotend, temperatures.hotend_target,
                   temperatures.has_hotend_target);
    } else if (word.size() > 2 && word.substr(0, 2) == "B:" && parse_number(word.substr(2))) {
      temperatures.has_bed = true;
      read_reading(words, i, word.substr(2), temperatures.bed, temperatures.bed_target,
                   temperatures.has_bed_target);
    }
  }
  if (!has_hotend) return std::nullopt;
  return temperatures;
}

// "ok", "ok N41 P15 B3" (ADVANCED_OK) or "ok T:..." (the answer to M105).
void parse_ok(std::string_view rest, PrinterReply& reply) {
  reply.ok = true;
  const std::vector<std::string_view> words = split_words(rest);
  if (!words.empty() && words.front().size() > 1 && words.front().front() == 'N') {
    reply.ok_line = parse_line_number(words.front());
  }
  for (const std::string_view word : words) {
    if (word.size() > 1 && word.front() == 'B' && word[1] != ':' && word[1] != '@') {
      reply.ok_queue_free = parse_line_number(word.substr(1));
    }
  }
  reply.temperatures = parse_temperatures(rest);
}

}  // namespace

PrinterReply parse_printer_reply(std::string_view raw) {
  PrinterReply reply;
  const std::string_view line = trim_space(raw);
  if (line == "ok" || starts_with_no_case(line, "ok ")) {
    parse_ok(line.substr(2), reply);
    return reply;
  }
  if (line == "start") {
    reply.start = true;
    return reply;
  }
  if (contains_no_case(line, "printer halted") || contains_no_case(line, "kill() called") ||
      contains_no_case(line, "printer stopped due to errors")) {
    reply.halted = true;
    return reply;
  }
  if (starts_with_no_case(line, "FIRMWARE_NAME:")) {
    // The name runs up to the next field ("SOURCE_CODE_URL:", "PROTOCOL_VERSION:", ...).
    std::string_view name = trim_space(line.substr(14));
    for (const std::string_view field : {" SOURCE_CODE_URL:", " PROTOCOL_VERSION:", " MACHINE_TYPE:"}) {
      name = name.substr(0, name.find(field));
    }
    reply.firmware_name = std::string(trim_space(name));
    return reply;
  }
  if (starts_with_no_case(line, "Cap:")) {
    const std::string_view rest = line.substr(4);
    const auto colon = rest.rfind(':');
    if (colon != std::string_view::npos) {
      reply.capability = std::string(trim_space(rest.substr(0, colon)));
      reply.capability_enabled = trim_space(rest.substr(colon + 1)) == "1";
    }
    return reply;
  }
  if (starts_with_no_case(line, "error:")) {
    reply.error = std::string(trim_space(line.substr(6)));
    return reply;
  }
  if (const auto resend = parse_resend(line)) {
    reply.resend_line = resend;
    return reply;
  }
  std::string_view body = line;
  if (starts_with_no_case(line, "echo:")) {
    body = trim_space(line.substr(5));
    reply.echo = std::string(body);
  }
  if (starts_with_no_case(body, "busy:")) {
    reply.busy = true;
    return reply;
  }
  if (!reply.echo) reply.temperatures = parse_temperatures(line);
  return reply;
}

}  // namespace nps::driver
