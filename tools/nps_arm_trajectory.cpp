// nps_arm_trajectory: a job's G-code as a serial arm's joint trajectory, in CSV, offline (no ROS).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "nonplanar_slicer/arm/arm_collision.hpp"
#include "nonplanar_slicer/arm/arm_trajectory.hpp"
#include "nonplanar_slicer/arm/arm_trajectory_csv.hpp"
#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"

namespace {

const char* kUsage =
    "usage: nps_arm_trajectory GCODE --arm URDF [--bed-pose x y z roll pitch yaw] -o OUT.csv\n"
    "                          [--base LINK] [--tip LINK] [--max-step-mm MM] [--quiet]\n"
    "       nps_arm_trajectory GCODE --arm URDF [--bed-pose ...] --report\n"
    "\n"
    "Plans the job of GCODE for the arm of URDF: the nozzle tip follows every move, the IK is solved\n"
    "along the whole path (refused, naming the G-code line and point, where the arm cannot follow),\n"
    "the time law keeps the joints within their limits, and the filament follows the tip's speed.\n"
    "  --arm URDF           the arm with its extruder tool (e.g. urdf/ur5e_extruder.urdf)\n"
    "  --bed-pose ...       pose of print_bed (the G-code origin) in the arm's base frame: m, rad\n"
    "                       (default 0.3 -0.1 0 0 0 0)\n"
    "  --base, --tip LINK   the chain's ends (default base_link, nozzle_tip)\n"
    "  --max-step-mm MM     tip samples along each move (default 1)\n"
    "  --no-collision-check skip the check of the arm's links against the material printed before\n"
    "  --report             no CSV: every stretch of the job the arm cannot follow (line, point, why),\n"
    "                       the joints' ranges and margins; exit 0 only if it can follow it all\n"
    "  -o FILE              the CSV: '# tip:', '# print_bed:', time_s,<joints>,extruder_mm\n";

double ParseNumber(const char* text, const char* what) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0') {
    throw nps::InputError(std::string(what) + ": '" + text + "' is not a number");
  }
  return value;
}

// Prints 'report' and returns the exit status: 0 when the arm can follow the whole job.
int PrintReport(const nps::ArmReachabilityReport& report, const nps::ArmModel& arm, const nps::ArmCellOptions& options) {
  std::printf("%s: %zu points, %s\n", arm.name().c_str(), report.points,
              report.reachable() ? "the arm can follow the whole job" : "the arm cannot follow the whole job");
  std::size_t listed = 0;
  for (const nps::ArmUnreachable& stretch : report.unreachable) {
    if (++listed > 20) {
      std::printf("  ... and %zu more stretches\n", report.unreachable.size() - 20);
      break;
    }
    std::printf("  lines %d-%d (%zu points): %s\n", stretch.first_line, stretch.last_line,
                stretch.last_point - stretch.first_point + 1, stretch.reason.c_str());
  }
  if (report.q_min.size() == static_cast<int>(arm.dof())) {
    for (std::size_t j = 0; j < arm.dof(); ++j) {
      std::printf("  %-20s %8.3f .. %8.3f rad (limits %.3f .. %.3f)\n", arm.joints()[j].name.c_str(), report.q_min(j),
                  report.q_max(j), arm.joints()[j].lower_rad, arm.joints()[j].upper_rad);
    }
    std::printf("  lowest manipulability %.4f (margin %.4f); closest to a limit: %s, %.3f rad\n",
                report.lowest_manipulability, options.min_manipulability, report.closest_limit_joint.c_str(),
                report.closest_limit_rad);
  }
  return report.reachable() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string gcode_path, arm_path, output, base = "base_link", tip = "nozzle_tip";
  double bed[6] = {0.3, -0.1, 0.0, 0.0, 0.0, 0.0};
  nps::ArmCellOptions options;
  bool quiet = false, check_collisions = true, report = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      auto value = [&](const char* what) {
        if (i + 1 >= argc) throw nps::InputError(std::string(what) + " needs a value");
        return argv[++i];
      };
      if (arg == "--arm") arm_path = value("--arm");
      else if (arg == "-o" || arg == "--output") output = value("-o");
      else if (arg == "--base") base = value("--base");
      else if (arg == "--tip") tip = value("--tip");
      else if (arg == "--max-step-mm") options.max_step_mm = ParseNumber(value("--max-step-mm"), "--max-step-mm");
      else if (arg == "--quiet" || arg == "-q") quiet = true;
      else if (arg == "--no-collision-check") check_collisions = false;
      else if (arg == "--report") report = true;
      else if (arg == "--bed-pose") {
        if (i + 6 >= argc) throw nps::InputError("--bed-pose needs six numbers: x y z (m) roll pitch yaw (rad)");
        for (double& v : bed) v = ParseNumber(argv[++i], "--bed-pose");
      } else if (arg == "-h" || arg == "--help") {
        std::cout << kUsage;
        return 0;
      } else if (!arg.empty() && arg[0] == '-') {
        throw nps::InputError("unknown option '" + arg + "'");
      } else if (gcode_path.empty()) {
        gcode_path = arg;
      } else {
        throw nps::InputError("one G-code file only; '" + arg + "' is a second");
      }
    }
    if (gcode_path.empty() || arm_path.empty() || (output.empty() && !report)) {
      std::cerr << kUsage;
      return 2;
    }
    options.bed_pose = nps::bed_pose_from_xyz_rpy(bed);
    const auto start = std::chrono::steady_clock::now();
    const nps::ArmModel arm = nps::ArmModel::from_file(arm_path, base, tip);
    std::ifstream in(gcode_path);
    if (!in) throw nps::InputError("G-code '" + gcode_path + "': cannot be read");
    const nps::ParsedGcode gcode = nps::read_gcode(in, gcode_path);
    if (report) return PrintReport(nps::report_arm_reachability(gcode, arm, options), arm, options);
    const auto read = std::chrono::steady_clock::now();
    nps::ArmTrajectory trajectory = nps::plan_arm_path(gcode, arm, options);
    const auto solved = std::chrono::steady_clock::now();
    nps::apply_time_law(arm, options, &trajectory);
    const auto timed = std::chrono::steady_clock::now();
    if (check_collisions) nps::refuse_arm_collisions(gcode, trajectory, arm, options, nps::ArmCollisionOptions{});
    const auto checked = std::chrono::steady_clock::now();
    auto seconds_between = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    std::ofstream out(output);
    if (!out) throw nps::InputError("output '" + output + "': cannot be written");
    nps::write_arm_trajectory_csv(out, trajectory, tip, options.bed_pose);
    out.close();
    if (!out) throw nps::InputError("output '" + output + "': writing failed");
    if (!quiet) {
      const double job_s = trajectory.samples.empty() ? 0.0 : trajectory.samples.back().time_s;
      std::printf("%s: %zu points, %.1f s of motion, lowest manipulability %.4f -> %s\n", arm.name().c_str(),
                  trajectory.samples.size(), job_s, trajectory.lowest_manipulability, output.c_str());
      std::printf("wall time: read %.3f s, IK %.3f s, time law %.3f s, collision check %.3f s\n",
                  seconds_between(start, read), seconds_between(read, solved), seconds_between(solved, timed),
                  seconds_between(timed, checked));
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "nps_arm_trajectory: " << e.what() << "\n";
    return 1;
  }
}
