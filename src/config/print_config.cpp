// Strict reading of options: YAML profiles (with 'inherits'), --set text values, option listing.
#include "nonplanar_slicer/config/print_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/config/option_table.hpp"

namespace nps {

namespace {

namespace fs = std::filesystem;

constexpr int kMaxInheritanceDepth = 16;

std::string range_text(const OptionSpec& spec) {
  const std::string unit = option_unit(spec.key);
  return format_number(spec.min) + ".." + format_number(spec.max) + (unit.empty() ? "" : " " + unit);
}

// The value as the user wrote it, for error messages.
std::string node_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsNull()) return "(nothing)";
  YAML::Emitter emitter;
  emitter << YAML::Flow << node;
  return emitter.c_str();
}

// At most 40 printable characters of 'text': an error about a file that is not a profile
// (a /slice caller may name any file) must not echo the file back.
std::string excerpt(const std::string& text) {
  constexpr std::size_t kShown = 40;
  std::string shown;
  for (std::size_t i = 0; i < text.size() && shown.size() < kShown; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    shown += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
  }
  return "'" + shown + (text.size() > kShown ? "...' (" + std::to_string(text.size()) + " characters)" : "'");
}

[[noreturn]] void fail_type(const std::string& source, const OptionSpec& spec,
                            const YAML::Node& node, const std::string& expected) {
  throw InputError(source + ": " + spec.key + " = " + node_text(node) + " is not " + expected);
}

void check_range(const std::string& source, const OptionSpec& spec, double value,
                 const std::string& shown) {
  if (!(value >= spec.min && value <= spec.max)) {
    throw InputError(source + ": " + spec.key + " = " + shown + " is out of range; allowed " +
                     range_text(spec));
  }
}

double read_number(const std::string& source, const OptionSpec& spec, const YAML::Node& node) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    fail_type(source, spec, node, "a number; expected " + range_text(spec));
  }
  check_range(source, spec, value, node.Scalar());
  return value;
}

long read_integer(const std::string& source, const OptionSpec& spec, const YAML::Node& node) {
  long value = 0;
  if (!node.IsScalar() || !YAML::convert<long>::decode(node, value)) {
    fail_type(source, spec, node, "a whole number; expected " + range_text(spec));
  }
  check_range(source, spec, static_cast<double>(value), node.Scalar());
  return value;
}

template <typename Enum>
Enum read_enum(const std::string& source, const OptionSpec& spec, const YAML::Node& node) {
  const std::vector<std::string>& names = enum_names<Enum>();
  if (node.IsScalar()) {
    const auto found = std::find(names.begin(), names.end(), node.Scalar());
    if (found != names.end()) return static_cast<Enum>(found - names.begin());
  }
  std::string allowed;
  for (const std::string& name : names) allowed += (allowed.empty() ? "" : " | ") + name;
  throw InputError(source + ": " + spec.key + " = " + node_text(node) +
                   " is not a known value; allowed " + allowed);
}

template <std::size_t N>
std::array<double, N> read_array(const std::string& source, const OptionSpec& spec,
                                 const YAML::Node& node) {
  if (!node.IsSequence() || node.size() != N) {
    fail_type(source, spec, node,
              "a list of " + std::to_string(N) + " numbers; expected [" +
                  (N == 2 ? std::string("x, y") : std::string("x, y, z")) + "] each in " +
                  range_text(spec));
  }
  std::array<double, N> values{};
  for (std::size_t i = 0; i < N; ++i) values[i] = read_number(source, spec, node[i]);
  return values;
}

// Stores 'node' into the option 'spec' of 'config', checking type and range.
void assign_option(PrintConfig& config, const OptionSpec& spec, const YAML::Node& node,
                   const std::string& source) {
  std::visit(
      [&](auto member) {
        using Value = std::decay_t<decltype(config.*member)>;
        if constexpr (std::is_same_v<Value, double>) {
          config.*member = read_number(source, spec, node);
        } else if constexpr (std::is_same_v<Value, int> || std::is_same_v<Value, long>) {
          config.*member = static_cast<Value>(read_integer(source, spec, node));
        } else if constexpr (std::is_same_v<Value, bool>) {
          bool value = false;
          if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
            fail_type(source, spec, node, "true or false");
          }
          config.*member = value;
        } else if constexpr (std::is_same_v<Value, std::string>) {
          if (!node.IsScalar()) fail_type(source, spec, node, "text");
          config.*member = node.Scalar();
        } else if constexpr (std::is_enum_v<Value>) {
          config.*member = read_enum<Value>(source, spec, node);
        } else {
          config.*member = read_array<std::tuple_size_v<Value>>(source, spec, node);
        }
      },
      spec.member);
}

[[noreturn]] void fail_unknown_key(const std::string& source, const std::string& key) {
  const std::string suggestion = closest_option_key(key);
  throw InputError(source + ": unknown option '" + key + "'" +
                   (suggestion.empty() ? std::string(" (list_options names the known ones)")
                                       : " (did you mean '" + suggestion + "'?)"));
}

YAML::Node parse_yaml(const std::string& yaml_text, const std::string& source) {
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw InputError(source + ": YAML syntax error at line " + std::to_string(error.mark.line + 1) +
                     ", column " + std::to_string(error.mark.column + 1) + ": " + error.msg);
  }
}

// Applies every key of the mapping 'root' except 'inherits', which only profile files know.
void apply_mapping(PrintConfig& config, const YAML::Node& root, const std::string& source,
                   bool inherits_allowed) {
  if (root.IsNull()) return;
  if (!root.IsMap()) {
    throw InputError(source + ": expected a mapping of 'option: value' lines, got " + excerpt(node_text(root)));
  }
  for (const auto& entry : root) {
    if (!entry.first.IsScalar()) throw InputError(source + ": option names must be plain text");
    const std::string key = entry.first.Scalar();
    if (key == "inherits") {
      if (!inherits_allowed) {
        throw InputError(source + ": 'inherits' only works in a profile file");
      }
      continue;
    }
    const OptionSpec* spec = find_option(key);
    if (!spec) fail_unknown_key(source, key);
    assign_option(config, *spec, entry.second, source);
  }
}

std::string read_text_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError("cannot read profile '" + path + "'");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

void load_profile_into(PrintConfig& config, const std::string& path,
                       std::vector<std::string>& chain) {
  const std::string canonical = fs::weakly_canonical(fs::path(path)).string();
  if (std::find(chain.begin(), chain.end(), canonical) != chain.end()) {
    throw InputError(path + ": 'inherits' forms a cycle through this profile");
  }
  if (static_cast<int>(chain.size()) >= kMaxInheritanceDepth) {
    throw InputError(path + ": 'inherits' is nested deeper than " +
                     std::to_string(kMaxInheritanceDepth) + " profiles");
  }
  chain.push_back(canonical);
  const YAML::Node root = parse_yaml(read_text_file(path), path);
  if (root.IsMap() && root["inherits"]) {
    const YAML::Node parent = root["inherits"];
    if (!parent.IsScalar() || parent.Scalar().empty()) {
      throw InputError(path + ": inherits = " + node_text(parent) + " is not a profile name");
    }
    const std::string folder = fs::path(path).parent_path().string();
    load_profile_into(config, resolve_profile_path(parent.Scalar(), folder.empty() ? "." : folder),
                      chain);
  }
  apply_mapping(config, root, path, true);
  chain.pop_back();
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

// Turns "x,y" or "[x, y]" into a YAML sequence so arrays share the profile's checks.
YAML::Node array_node_from_text(const std::string& text) {
  std::string inner = trim(text);
  if (inner.size() >= 2 && inner.front() == '[' && inner.back() == ']') {
    inner = inner.substr(1, inner.size() - 2);
  }
  YAML::Node sequence(YAML::NodeType::Sequence);
  std::stringstream parts(inner);
  std::string part;
  while (std::getline(parts, part, ',')) sequence.push_back(YAML::Node(trim(part)));
  return sequence;
}

bool is_array_option(const OptionSpec& spec) {
  return std::holds_alternative<std::array<double, 2> PrintConfig::*>(spec.member) ||
         std::holds_alternative<std::array<double, 3> PrintConfig::*>(spec.member);
}

std::string type_name(const OptionSpec& spec) {
  switch (spec.member.index()) {
    case 0: return "float";
    case 1:
    case 2: return "int";
    case 3: return "bool";
    case 4: return "string";
    case 5: return "float[2]";
    case 6: return "float[3]";
    default: return "enum";
  }
}

template <typename Enum>
std::string enum_choices() {
  std::string text;
  for (const std::string& name : enum_names<Enum>()) text += (text.empty() ? "" : " | ") + name;
  return text;
}

std::string allowed_text(const OptionSpec& spec) {
  const std::string choices = std::visit(
      [](auto member) {
        using Value = std::remove_reference_t<decltype(PrintConfig().*member)>;
        if constexpr (std::is_enum_v<Value>) return enum_choices<Value>();
        return std::string();
      },
      spec.member);
  if (!choices.empty()) return choices;
  if (std::holds_alternative<bool PrintConfig::*>(spec.member)) return "true | false";
  if (std::holds_alternative<std::string PrintConfig::*>(spec.member)) return "text";
  return range_text(spec);
}

}  // namespace

PrintConfig load_profile(const std::string& path) {
  PrintConfig config;
  std::vector<std::string> chain;
  load_profile_into(config, path, chain);
  return config;
}

void apply_yaml(PrintConfig& config, const std::string& yaml_text, const std::string& source) {
  apply_mapping(config, parse_yaml(yaml_text, source), source, false);
}

void set_option(PrintConfig& config, const std::string& key, const std::string& value) {
  const OptionSpec* spec = find_option(key);
  if (!spec) fail_unknown_key("--set", key);
  if (std::holds_alternative<std::string PrintConfig::*>(spec->member)) {
    config.*std::get<std::string PrintConfig::*>(spec->member) = value;
    return;
  }
  const YAML::Node node = is_array_option(*spec) ? array_node_from_text(value)
                                                 : YAML::Node(trim(value));
  assign_option(config, *spec, node, "--set");
}

std::string resolve_profile_path(const std::string& name_or_path, const std::string& profiles_dir) {
  const fs::path given(name_or_path);
  if (fs::is_regular_file(given)) return given.string();
  const bool looks_like_path = name_or_path.find('/') != std::string::npos ||
                               given.extension() == ".yaml" || given.extension() == ".yml";
  if (!looks_like_path) {
    for (const char* extension : {".yaml", ".yml"}) {
      const fs::path candidate = fs::path(profiles_dir) / (name_or_path + extension);
      if (fs::is_regular_file(candidate)) return candidate.string();
    }
  }
  std::vector<std::string> known;
  std::error_code ignored;
  for (const auto& entry : fs::directory_iterator(profiles_dir, ignored)) {
    const fs::path& file = entry.path();
    if (file.extension() == ".yaml" || file.extension() == ".yml") {
      known.push_back(file.stem().string());
    }
  }
  std::sort(known.begin(), known.end());
  std::string names;
  for (const std::string& name : known) names += (names.empty() ? "" : ", ") + name;
  throw InputError("profile '" + name_or_path + "' not found; known profiles in " + profiles_dir +
                   ": " + (names.empty() ? "(none)" : names) + ", or give a path to a .yaml file");
}

std::vector<OptionInfo> list_options() {
  std::vector<OptionInfo> options;
  for (const OptionSpec& spec : option_table()) {
    options.push_back({spec.key, type_name(spec), allowed_text(spec)});
  }
  return options;
}

}  // namespace nps
