// libFuzzer target: the strict YAML profile reader (apply_yaml over the option table) and validate.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_check.hpp"
#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/config/option_table.hpp"
#include "nonplanar_slicer/config/print_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  nps::PrintConfig config;
  try {
    nps::apply_yaml(config, text, "fuzz.yaml");
  } catch (const nps::InputError&) {
    return 0;
  }
  try {
    nps::validate(config);
  } catch (const nps::InputError&) {
  }
  // Whatever a profile could set, --set must be able to set again from the text the CLI and the
  // node print for it, and printing it again must give the same text.
  for (const nps::OptionSpec& spec : nps::option_table()) {
    const std::string shown = nps::format_option(config, spec.key).value();
    nps::PrintConfig again;
    try {
      nps::set_option(again, spec.key, shown);
    } catch (const nps::InputError& error) {
      std::fprintf(stderr, "%s = '%s': %s\n", spec.key, shown.c_str(), error.what());
      nps::fuzz::require(false, "a value a profile set can be set again from its printed text");
    }
    nps::fuzz::require(nps::format_option(again, spec.key).value() == shown, "printing an option is stable");
  }
  return 0;
}
