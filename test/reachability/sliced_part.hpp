// Slices a mesh in-process with a shipped profile and hands the G-code to the independent checker.
#pragma once

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "checker/part_judgement.hpp"
#include "nonplanar_slicer/config/print_config.hpp"
#include "nonplanar_slicer/geometry/triangle_mesh.hpp"
#include "nonplanar_slicer/pipeline/slicer.hpp"

namespace nps::check {

// A shipped profile ('name' under config/printers/) with 'overrides' (key, value) applied.
PrintConfig shipped_profile(const std::string& name,
                            const std::vector<std::pair<std::string, std::string>>& overrides = {});

struct SlicedPart {
  std::string gcode;
  Judgement judgement;
  std::string slicer_report;  // the slicer's verdict per candidate surface, for failure messages
};

// Places and slices 'mesh' with 'config', writes its G-code and judges it (with the brute-force
// reachability when 'with_reachability'), by 'options' or else by options_from(config).
SlicedPart slice_and_judge(const TriangleMesh& mesh, const PrintConfig& config, bool with_reachability);
SlicedPart slice_and_judge(const TriangleMesh& mesh, const PrintConfig& config, bool with_reachability,
                           const CheckOptions& options);

// Writes the G-code of 'result' to 'out' as slicer.write_gcode does, and fails the running test
// unless the checker finds the print order held in it (print_order.hpp): every test that slices
// a part writes its G-code through here.
void write_checked_gcode(const Slicer& slicer, SliceResult& result, std::ostream& out);

// For a test that ran nps_slice with 'arguments' (as on its command line, single quotes allowed)
// and got exit 0: fails the running test unless the checker finds the print order held in the
// G-code of its -o, judged with the --profile and --set options given there.
void expect_cli_print_order(const std::string& arguments);

}  // namespace nps::check
