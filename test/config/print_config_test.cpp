// Tests of the option reader: shipped profiles load, and bad input is answered with clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/config/option_table.hpp"
#include "nonplanar_slicer/config/print_config.hpp"

namespace nps {
namespace {

namespace fs = std::filesystem;

const std::string kProfilesDir = std::string(NPS_SOURCE_DIR) + "/config/printers";

// The message of the InputError 'action' throws, or "" when it throws none.
template <typename Action>
std::string input_error_of(Action action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

#define EXPECT_MESSAGE_HAS(message, part) \
  EXPECT_NE((message).find(part), std::string::npos) << "message: '" << (message) << "'"

TEST(PrintConfig, EveryShippedProfileLoadsAndValidates) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kProfilesDir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    PrintConfig config;
    ASSERT_NO_THROW(config = load_profile(entry.path().string()));
    EXPECT_NO_THROW(validate(config));
    EXPECT_FALSE(config.start_gcode.empty());
    EXPECT_FALSE(config.end_gcode.empty());
  }
  EXPECT_GE(count, 2) << "expected the ultimaker2 and generic_marlin profiles";
}

TEST(PrintConfig, DefaultsValidate) { EXPECT_NO_THROW(validate(PrintConfig())); }

TEST(PrintConfig, Ultimaker2ProfileHasTheMachineOfTheThesis) {
  const PrintConfig config = load_profile(resolve_profile_path("ultimaker2", kProfilesDir));
  EXPECT_DOUBLE_EQ(config.nozzle_diameter_mm, 0.4);
  EXPECT_DOUBLE_EQ(config.filament_diameter_mm, 2.85);
  EXPECT_DOUBLE_EQ(config.bed_size_mm[0], 223.0);
  EXPECT_DOUBLE_EQ(config.bed_size_mm[1], 223.0);
  EXPECT_DOUBLE_EQ(config.max_print_height_mm, 205.0);
  EXPECT_DOUBLE_EQ(config.machine_max_feedrate_z_mm_s, 40.0);
}

TEST(PrintConfig, UnknownKeyNamesSourceKeyAndSuggestion) {
  PrintConfig config;
  const std::string message =
      input_error_of([&] { apply_yaml(config, "layer_heigth_mm: 0.2\n", "profile.yaml"); });
  EXPECT_EQ(message,
            "profile.yaml: unknown option 'layer_heigth_mm' (did you mean 'layer_height_mm'?)");
}

TEST(PrintConfig, OutOfRangeNamesKeyValueAndRange) {
  PrintConfig config;
  const std::string message =
      input_error_of([&] { apply_yaml(config, "layer_height_mm: -0.2\n", "profile.yaml"); });
  EXPECT_EQ(message, "profile.yaml: layer_height_mm = -0.2 is out of range; allowed 0.01..2 mm");
}

TEST(PrintConfig, WrongTypesAreRejected) {
  PrintConfig config;
  const std::string not_number =
      input_error_of([&] { apply_yaml(config, "layer_height_mm: thick\n", "p.yaml"); });
  EXPECT_MESSAGE_HAS(not_number, "p.yaml: layer_height_mm = thick is not a number");
  EXPECT_MESSAGE_HAS(not_number, "0.01..2 mm");

  const std::string not_integer =
      input_error_of([&] { apply_yaml(config, "perimeters: 2.5\n", "p.yaml"); });
  EXPECT_MESSAGE_HAS(not_integer, "perimeters = 2.5 is not a whole number");

  const std::string not_bool =
      input_error_of([&] { apply_yaml(config, "gap_fill: maybe\n", "p.yaml"); });
  EXPECT_MESSAGE_HAS(not_bool, "gap_fill = maybe is not true or false");

  const std::string bad_enum =
      input_error_of([&] { apply_yaml(config, "infill_pattern: lightning\n", "p.yaml"); });
  EXPECT_MESSAGE_HAS(bad_enum, "rectilinear | grid | concentric | gyroid | honeycomb");

  const std::string short_array =
      input_error_of([&] { apply_yaml(config, "bed_size_mm: [200]\n", "p.yaml"); });
  EXPECT_MESSAGE_HAS(short_array, "bed_size_mm");
  EXPECT_MESSAGE_HAS(short_array, "list of 2 numbers");

  const std::string syntax =
      input_error_of([&] { apply_yaml(config, "layer_height_mm: [0.2\n", "p.yaml"); });
  EXPECT_MESSAGE_HAS(syntax, "p.yaml: YAML syntax error");
}

TEST(PrintConfig, AppliedValuesOverrideOnlyTheirKeys) {
  PrintConfig config;
  apply_yaml(config, "layer_height_mm: 0.1\ninfill_pattern: grid\nbed_size_mm: [300, 250]\n",
             "overrides");
  EXPECT_DOUBLE_EQ(config.layer_height_mm, 0.1);
  EXPECT_EQ(config.infill_pattern, InfillPattern::Grid);
  EXPECT_DOUBLE_EQ(config.bed_size_mm[1], 250.0);
  EXPECT_DOUBLE_EQ(config.first_layer_height_mm, PrintConfig().first_layer_height_mm);
  EXPECT_NO_THROW(apply_yaml(config, "", "empty"));
}

TEST(PrintConfig, SetOptionParsesEachType) {
  PrintConfig config;
  set_option(config, "layer_height_mm", "0.15");
  set_option(config, "perimeters", "4");
  set_option(config, "gap_fill", "false");
  set_option(config, "seam_position", "rear");
  set_option(config, "bed_size_mm", "250,210");
  set_option(config, "rotation_deg", "[0, 0, 90]");
  set_option(config, "printer_name", "my printer");
  EXPECT_DOUBLE_EQ(config.layer_height_mm, 0.15);
  EXPECT_EQ(config.perimeters, 4);
  EXPECT_FALSE(config.gap_fill);
  EXPECT_EQ(config.seam_position, SeamPosition::Rear);
  EXPECT_DOUBLE_EQ(config.bed_size_mm[0], 250.0);
  EXPECT_DOUBLE_EQ(config.rotation_deg[2], 90.0);
  EXPECT_EQ(config.printer_name, "my printer");
  EXPECT_MESSAGE_HAS(input_error_of([&] { set_option(config, "perimeter", "3"); }),
                     "did you mean 'perimeters'?");
  EXPECT_MESSAGE_HAS(input_error_of([&] { set_option(config, "scale", "0"); }),
                     "scale = 0 is out of range; allowed 0.001..1000");
}

TEST(PrintConfig, EveryOptionRoundTripsThroughSetOption) {
  PrintConfig changed = load_profile(resolve_profile_path("ultimaker2", kProfilesDir));
  changed.infill_pattern = InfillPattern::Concentric;
  changed.translation_mm = {1.5, -2.25, 3.0};
  PrintConfig copy;
  for (const OptionInfo& option : list_options()) {
    const auto text = format_option(changed, option.key);
    ASSERT_TRUE(text.has_value()) << option.key;
    ASSERT_NO_THROW(set_option(copy, option.key, *text)) << option.key << " = " << *text;
    EXPECT_EQ(format_option(copy, option.key), text) << option.key;
  }
  EXPECT_EQ(copy.start_gcode, changed.start_gcode);
  EXPECT_EQ(copy.infill_pattern, InfillPattern::Concentric);
  EXPECT_DOUBLE_EQ(copy.translation_mm[1], -2.25);
}

TEST(PrintConfig, ListOptionsGivesTypeAndRangeOfEveryKey) {
  const std::vector<OptionInfo> options = list_options();
  EXPECT_GT(options.size(), 60u);
  bool found = false;
  for (const OptionInfo& option : options) {
    EXPECT_FALSE(option.range.empty()) << option.key;
    if (option.key == "layer_height_mm") {
      found = true;
      EXPECT_EQ(option.type, "float");
      EXPECT_EQ(option.range, "0.01..2 mm");
    }
    if (option.key == "infill_pattern") EXPECT_EQ(option.type, "enum");
    if (option.key == "bed_size_mm") EXPECT_EQ(option.type, "float[2]");
  }
  EXPECT_TRUE(found);
}

TEST(PrintConfig, ValidateRejectsBadCombinations) {
  PrintConfig thick;
  thick.layer_height_mm = 0.35;
  const std::string too_thick = input_error_of([&] { validate(thick); });
  EXPECT_MESSAGE_HAS(too_thick, "layer_height_mm = 0.35 mm is too thick");
  EXPECT_MESSAGE_HAS(too_thick, "at most 0.32 mm");

  PrintConfig first_thick;
  first_thick.first_layer_height_mm = 0.4;
  EXPECT_MESSAGE_HAS(input_error_of([&] { validate(first_thick); }), "first_layer_height_mm");

  PrintConfig wide;
  wide.extrusion_width_mm = 1.5;
  EXPECT_MESSAGE_HAS(input_error_of([&] { validate(wide); }), "allowed 0.24..1.2 mm");

  PrintConfig nothing;
  nothing.perimeters = 0;
  nothing.infill_density_percent = 0.0;
  nothing.top_solid_layers = 0;
  nothing.bottom_solid_layers = 0;
  EXPECT_MESSAGE_HAS(input_error_of([&] { validate(nothing); }), "nothing to print");

  PrintConfig out_of_range;
  out_of_range.fan_speed_percent = 150;
  EXPECT_MESSAGE_HAS(input_error_of([&] { validate(out_of_range); }),
                     "fan_speed_percent = 150 is out of range; allowed 0..100 %");
}

class ProfileFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() /
              ("nps_config_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
               "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path path = folder_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  fs::path folder_;
};

TEST_F(ProfileFolder, InheritsAppliesTheParentFirst) {
  write("base.yaml", "layer_height_mm: 0.1\nperimeters: 5\n");
  const std::string child = write("child.yaml", "inherits: base\nperimeters: 3\n");
  const PrintConfig config = load_profile(child);
  EXPECT_DOUBLE_EQ(config.layer_height_mm, 0.1);
  EXPECT_EQ(config.perimeters, 3);
}

TEST_F(ProfileFolder, InheritanceCyclesAndMissingParentsAreErrors) {
  const std::string a = write("a.yaml", "inherits: b\n");
  write("b.yaml", "inherits: a\n");
  EXPECT_MESSAGE_HAS(input_error_of([&] { load_profile(a); }), "cycle");
  const std::string orphan = write("orphan.yaml", "inherits: nobody\n");
  const std::string message = input_error_of([&] { load_profile(orphan); });
  EXPECT_MESSAGE_HAS(message, "profile 'nobody' not found");
  EXPECT_MESSAGE_HAS(message, "orphan");
}

TEST_F(ProfileFolder, ProfileErrorsNameTheFile) {
  const std::string path = write("typo.yaml", "nozzle_diameter: 0.4\n");
  const std::string message = input_error_of([&] { load_profile(path); });
  EXPECT_MESSAGE_HAS(message, path + ": unknown option 'nozzle_diameter'");
  EXPECT_MESSAGE_HAS(message, "did you mean 'nozzle_diameter_mm'?");
  EXPECT_MESSAGE_HAS(input_error_of([&] { load_profile((folder_ / "missing.yaml").string()); }),
                     "cannot read profile");
}

TEST(PrintConfig, ResolveProfilePathListsKnownNames) {
  EXPECT_EQ(fs::path(resolve_profile_path("generic_marlin", kProfilesDir)).filename(),
            "generic_marlin.yaml");
  const std::string message = input_error_of([&] { resolve_profile_path("prusa_mk9", kProfilesDir); });
  EXPECT_MESSAGE_HAS(message, "ultimaker2");
  EXPECT_MESSAGE_HAS(message, "generic_marlin");
}

TEST(FormatNumber, IsCompactAndDeterministic) {
  EXPECT_EQ(format_number(0.2), "0.2");
  EXPECT_EQ(format_number(210.0), "210");
  EXPECT_EQ(format_number(-0.0000001), "0");
  EXPECT_EQ(format_number(1.23456789, 3), "1.235");
  EXPECT_EQ(format_number(-1.5, 3), "-1.5");
}

}  // namespace
}  // namespace nps
