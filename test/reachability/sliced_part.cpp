// Slices in-process (nps::Slicer) and judges the written G-code with nps::check, for the checker's tests.
#include "reachability/sliced_part.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "checker/print_order.hpp"

namespace nps::check {

PrintConfig shipped_profile(const std::string& name,
                            const std::vector<std::pair<std::string, std::string>>& overrides) {
  PrintConfig config = load_profile(resolve_profile_path(name, default_package_dir() + "/config/printers"));
  for (const auto& [key, value] : overrides) set_option(config, key, value);
  return config;
}

SlicedPart slice_and_judge(const TriangleMesh& mesh, const PrintConfig& config, bool with_reachability) {
  return slice_and_judge(mesh, config, with_reachability, options_from(config));
}

SlicedPart slice_and_judge(const TriangleMesh& mesh, const PrintConfig& config, bool with_reachability,
                           const CheckOptions& options) {
  const Slicer slicer(config);
  SliceResult result = slicer.plan(mesh);
  std::ostringstream gcode;
  write_checked_gcode(slicer, result, gcode);
  SlicedPart part;
  part.gcode = gcode.str();
  for (const NonplanarSurface& s : result.surfaces)
    if (s.reason.rfind("flat", 0) != 0 && s.reason.rfind("too small", 0) != 0)
      part.slicer_report += "\n    slicer: " + std::string(verdict_name(s.verdict)) + ": " + s.reason;
  TriangleMesh placed = mesh;
  place_part(placed, config);
  part.judgement = judge(placed, part.gcode, options, with_reachability);
  return part;
}

void write_checked_gcode(const Slicer& slicer, SliceResult& result, std::ostream& out) {
  std::ostringstream text;
  slicer.write_gcode(result, text);
  const PrintOrderReport order = check_print_order(text.str(), slicer.config());
  EXPECT_TRUE(order.holds()) << "print order: " << order.summary();
  out << text.str();
}

void expect_cli_print_order(const std::string& arguments) {
  std::vector<std::string> words;
  std::string word;
  bool quoted = false, any = false;
  for (const char c : arguments) {
    if (c == '\'') {
      quoted = !quoted;
      any = true;
    } else if (c == ' ' && !quoted) {
      if (any) words.push_back(word);
      word.clear();
      any = false;
    } else {
      word += c;
      any = true;
    }
  }
  if (any) words.push_back(word);
  std::string profile = "generic_marlin", gcode;
  std::vector<std::pair<std::string, std::string>> sets;
  for (std::size_t i = 0; i + 1 < words.size(); ++i) {
    if (words[i] == "-o") gcode = words[i + 1];
    if (words[i] == "--profile") profile = words[i + 1];
    if (words[i] == "--set") {
      const std::size_t eq = words[i + 1].find('=');
      if (eq != std::string::npos) sets.emplace_back(words[i + 1].substr(0, eq), words[i + 1].substr(eq + 1));
    }
  }
  if (gcode.empty()) return;
  const PrintOrderReport order = check_print_order_of_file(gcode, shipped_profile(profile, sets));
  EXPECT_TRUE(order.holds()) << "print order of nps_slice " << arguments << ": " << order.summary();
}

}  // namespace nps::check
