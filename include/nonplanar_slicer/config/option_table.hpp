// The table of every PrintConfig option: key, type, allowed range and where it lives.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "nonplanar_slicer/config/print_config.hpp"

namespace nps {

// Where an option is stored in PrintConfig; the alternative also tells its type.
using OptionMember = std::variant<double PrintConfig::*, int PrintConfig::*, long PrintConfig::*,
                                  bool PrintConfig::*, std::string PrintConfig::*,
                                  std::array<double, 2> PrintConfig::*,
                                  std::array<double, 3> PrintConfig::*,
                                  InfillPattern PrintConfig::*, SeamPosition PrintConfig::*,
                                  CollisionModel PrintConfig::*, IroningType PrintConfig::*,
                                  SupportMode PrintConfig::*, SupportPattern PrintConfig::*>;

struct OptionSpec {
  const char* key;
  OptionMember member;
  double min = 0.0;  // numbers and every element of arrays; unused for other types
  double max = 0.0;
};

// The names of an enum option's values, indexed by the enum's value ("rectilinear", ...).
template <typename Enum>
const std::vector<std::string>& enum_names();
template <>
const std::vector<std::string>& enum_names<InfillPattern>();
template <>
const std::vector<std::string>& enum_names<SeamPosition>();
template <>
const std::vector<std::string>& enum_names<CollisionModel>();
template <>
const std::vector<std::string>& enum_names<IroningType>();
template <>
const std::vector<std::string>& enum_names<SupportMode>();
template <>
const std::vector<std::string>& enum_names<SupportPattern>();

// All options in the order a profile lists them.
const std::vector<OptionSpec>& option_table();

// The spec of 'key', or nullptr when no option has that name.
const OptionSpec* find_option(const std::string& key);

// The known key closest to 'key' by edit distance, or "" when none is plausibly meant.
std::string closest_option_key(const std::string& key);

// The unit an option's name declares ("mm", "mm/s", "%", ...), "" for unitless ones.
std::string option_unit(const std::string& key);

// The text form of 'key' in 'config' ("0.2", "true", "rectilinear", "[200, 200]"), as
// set_option reads it back; nullopt for unknown keys.
std::optional<std::string> format_option(const PrintConfig& config, const std::string& key);

// Formats a number compactly and deterministically: up to 'decimals' decimals, no trailing
// zeros, no "-0" ("0.2", "210", "-1.5").
std::string format_number(double value, int decimals = 6);

}  // namespace nps
