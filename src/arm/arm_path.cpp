// The IK along a job: tip samples on every G-code move, each solved from the sample before, the
// tool's free turn about its axis spent on keeping away from singularities and joint limits.
#include "nonplanar_slicer/arm/arm_trajectory.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "nonplanar_slicer/common/error.hpp"

namespace nps {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A tip position the IK is to reach, before it is solved.
struct TipTarget {
  Vec3 tip_mm;
  double filament_mm;
  double feed_mm_s;
  int gcode_line;
};

std::string PointText(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f) mm", p.x(), p.y(), p.z());
  return text;
}

[[noreturn]] void Refuse(const TipTarget& target, const std::string& why) {
  throw InputError("arm trajectory: G-code line " + std::to_string(target.gcode_line) + ", point " +
                   PointText(target.tip_mm) + " (print_bed frame): " + why);
}

// A G92 that sets X, Y or Z after the first move shifts the G-code's frame under the arm.
void RefuseAxisResets(const ParsedGcode& gcode) {
  for (const GcodeCommand& command : gcode.commands) {
    if (command.code != "G92" || command.move_index == 0) continue;
    if (command.text.find_first_of("XYZxyz") != std::string::npos) {
      throw InputError("arm trajectory: G-code line " + std::to_string(command.line) + " (" + command.text +
                       ") sets the position of an axis in the middle of the job; the arm's frame cannot "
                       "shift, so slice without it in the profile's G-code (G92 E0 is fine)");
    }
  }
}

// The tip targets of 'gcode' in order: every move cut into steps of at most 'max_step_mm',
// filament spread over each move by length; a retract or unretract is one step of filament only.
std::vector<TipTarget> SampleMoves(const ParsedGcode& gcode, double max_step_mm) {
  std::vector<TipTarget> targets;
  if (gcode.moves.empty()) return targets;
  const GcodeMove& first = gcode.moves.front();
  targets.push_back({first.from, first.e_from, first.feedrate_mm_s, 0});
  for (const GcodeMove& move : gcode.moves) {
    const Vec3 from = targets.back().tip_mm;
    if ((move.from - from).norm() > 1e-9) {  // G28 put the machine elsewhere: the arm travels there
      const double length = (move.from - from).norm();
      const int steps = std::max(1, static_cast<int>(std::ceil(length / max_step_mm)));
      for (int i = 1; i <= steps; ++i) {
        targets.push_back({from + (move.from - from) * (double(i) / steps), targets.back().filament_mm,
                           move.feedrate_mm_s, move.line});
      }
    }
    const double length = move.length_mm();
    const double e0 = targets.back().filament_mm;
    const double filament = move.filament_mm();
    if (length <= 0.0) {
      if (filament != 0.0) targets.push_back({move.to, e0 + filament, move.feedrate_mm_s, move.line});
      continue;
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(length / max_step_mm)));
    for (int i = 1; i <= steps; ++i) {
      const double f = double(i) / steps;
      targets.push_back({move.from + (move.to - move.from) * f, e0 + filament * f, move.feedrate_mm_s, move.line});
    }
  }
  return targets;
}

// How far 'q' stays inside the limits of 'arm' (rad; negative: outside).
double LimitClearance(const ArmModel& arm, const Eigen::VectorXd& q) {
  double clearance = 1e9;
  for (std::size_t j = 0; j < arm.dof(); ++j) {
    clearance = std::min({clearance, q(j) - arm.joints()[j].lower_rad, arm.joints()[j].upper_rad - q(j)});
  }
  return clearance;
}

// One IK answer for a tip target at a tool turn.
struct Solution {
  bool reached = false;
  Eigen::VectorXd q;
  double turn_rad = 0.0;
  double manipulability = 0.0;
  double limit_clearance = 0.0;
  double largest_step_rad = 0.0;
  std::size_t step_joint = 0;
};

class PathSolver {
 public:
  PathSolver(const ArmModel& arm, const ArmCellOptions& options) : arm_(arm), options_(options) {}

  // Solves from 'seed'; the step is measured from 'from' (the joints of the sample before).
  Solution solve(const TipTarget& target, double turn_rad, const Eigen::VectorXd& seed,
                 const Eigen::VectorXd& from) const {
    const Eigen::Isometry3d goal = options_.bed_pose * Eigen::Translation3d(target.tip_mm * 1e-3) *
                                   Eigen::AngleAxisd(turn_rad, Eigen::Vector3d::UnitZ());
    Solution s;
    s.turn_rad = turn_rad;
    s.reached = arm_.solve(goal, seed, &s.q);
    if (!s.reached) return s;
    s.manipulability = arm_.manipulability(s.q);
    s.limit_clearance = LimitClearance(arm_, s.q);
    const Eigen::VectorXd step = (s.q - from).cwiseAbs();
    s.largest_step_rad = step.maxCoeff(&s.step_joint);
    return s;
  }

  // Good enough to take without looking at other turns.
  bool comfortable(const Solution& s) const {
    return s.reached && s.manipulability >= 2.0 * options_.min_manipulability &&
           s.limit_clearance >= options_.limit_margin_rad && s.largest_step_rad <= options_.max_joint_step_rad;
  }
  bool acceptable(const Solution& s) const {
    return s.reached && s.manipulability >= options_.min_manipulability && s.limit_clearance >= 0.0 &&
           s.largest_step_rad <= options_.max_joint_step_rad;
  }
  // Which of two acceptable solutions keeps further from trouble.
  static bool better(const Solution& a, const Solution& b, double margin) {
    const double a_score = a.manipulability * std::min(1.0, std::max(0.0, a.limit_clearance) / margin);
    const double b_score = b.manipulability * std::min(1.0, std::max(0.0, b.limit_clearance) / margin);
    return a_score > b_score;
  }

  // The first point: the best turn of a full circle (every 10 deg), solved from the home pose.
  // Every 60 deg first: a point none of those reach is taken as out of reach without the rest
  // (a report of a job far out of reach would otherwise spend 36 failing solves a point).
  Solution first(const TipTarget& target) const {
    Solution best;
    for (int pass = 0; pass < 2 && (pass == 0 || best.reached); ++pass) {
      for (int k = 0; k < 36; ++k) {
        if ((pass == 0) != (k % 6 == 0)) continue;
        Solution s = solve(target, -kPi + k * kPi / 18.0, options_.home, options_.home);
        s.largest_step_rad = 0.0;  // nothing moved before the first point
        if (!s.reached || s.limit_clearance < 0.0) continue;
        if (!best.reached || better(s, best, options_.limit_margin_rad)) best = s;
      }
    }
    if (!best.reached) Refuse(target, "the arm cannot reach it with the tool vertical at any turn of the tool (outside the workspace)");
    if (best.manipulability < options_.min_manipulability) {
      Refuse(target, "every way to reach it is too near a singularity (manipulability " +
                         std::to_string(best.manipulability) + " < " + std::to_string(options_.min_manipulability) + ")");
    }
    return best;
  }

  // A later point: the turn of the sample before, else a small turn either way. 'seed': where
  // the joints are expected (the last step once more saves the solver iterations).
  Solution next(const TipTarget& target, const Solution& previous, const Eigen::VectorXd& seed) const {
    const Solution same = solve(target, previous.turn_rad, seed, previous.q);
    if (comfortable(same)) return same;
    const double step = options_.tool_turn_step_deg * kPi / 180.0;
    Solution best = acceptable(same) ? same : Solution{};
    for (double turn : {previous.turn_rad - step, previous.turn_rad + step}) {
      const Solution s = solve(target, turn, previous.q, previous.q);
      if (acceptable(s) && (!best.reached || better(s, best, options_.limit_margin_rad))) best = s;
    }
    if (best.reached) return best;
    explain(target, same);
  }

 private:
  [[noreturn]] void explain(const TipTarget& target, const Solution& s) const {
    if (!s.reached) Refuse(target, "the arm cannot reach it with the tool vertical (outside the workspace)");
    const std::string& joint = arm_.joints()[s.step_joint].name;
    if (s.largest_step_rad > options_.max_joint_step_rad) {
      Refuse(target, "joint '" + joint + "' would jump by " + std::to_string(s.largest_step_rad) +
                         " rad in one step (more than " + std::to_string(options_.max_joint_step_rad) +
                         "): the IK changes branch or passes a singularity there");
    }
    if (s.limit_clearance < 0.0) Refuse(target, "a joint would leave its limits (URDF <limit>)");
    Refuse(target, "too near a singularity (manipulability " + std::to_string(s.manipulability) + " < " +
                       std::to_string(options_.min_manipulability) + ")");
  }

  const ArmModel& arm_;
  const ArmCellOptions& options_;
};

}  // namespace

// The planning of plan_arm_path; with a 'report', a refused point is recorded instead of thrown
// and the next point starts afresh from the home pose (the samples then have gaps).
ArmTrajectory Plan(const ParsedGcode& gcode, const ArmModel& arm, const ArmCellOptions& options,
                   ArmReachabilityReport* report) {
  if (static_cast<std::size_t>(options.home.size()) != arm.dof()) {
    throw InputError("arm trajectory: the home pose has " + std::to_string(options.home.size()) +
                     " joint values, the arm '" + arm.name() + "' has " + std::to_string(arm.dof()) + " joints");
  }
  if (!(options.max_step_mm > 0.0)) throw InputError("arm trajectory: max_step_mm must be > 0");
  RefuseAxisResets(gcode);
  const std::vector<TipTarget> targets = SampleMoves(gcode, options.max_step_mm);
  ArmTrajectory trajectory;
  for (const ArmJoint& joint : arm.joints()) trajectory.joint_names.push_back(joint.name);
  if (targets.empty()) return trajectory;
  const PathSolver solver(arm, options);
  trajectory.samples.reserve(targets.size());
  Solution solution;
  Eigen::VectorXd before;  // the joints two samples back
  trajectory.lowest_manipulability = 1e9;
  bool afresh = true;  // the first point, or the first after a refused one
  for (std::size_t i = 0; i < targets.size(); ++i) {
    try {
      if (afresh) {
        solution = solver.first(targets[i]);
        before = solution.q;
      } else {
        const Eigen::VectorXd seed = Eigen::VectorXd(2.0 * solution.q - before);
        before = solution.q;
        solution = solver.next(targets[i], solution, seed);
      }
      afresh = false;
    } catch (const InputError& e) {
      if (!report) throw;
      afresh = true;
      auto& stretches = report->unreachable;
      if (!stretches.empty() && stretches.back().last_point == i - 1) {
        stretches.back().last_point = i;
        stretches.back().last_line = targets[i].gcode_line;
      } else {
        stretches.push_back({targets[i].gcode_line, targets[i].gcode_line, i, i, targets[i].tip_mm, e.what()});
      }
      continue;
    }
    ArmSample sample;
    sample.q = solution.q;
    sample.tip_mm = targets[i].tip_mm;
    sample.tool_turn_rad = solution.turn_rad;
    sample.filament_mm = targets[i].filament_mm;
    sample.feed_mm_s = targets[i].feed_mm_s;
    sample.gcode_line = targets[i].gcode_line;
    sample.manipulability = solution.manipulability;
    trajectory.lowest_manipulability = std::min(trajectory.lowest_manipulability, solution.manipulability);
    trajectory.samples.push_back(std::move(sample));
  }
  return trajectory;
}

ArmTrajectory plan_arm_path(const ParsedGcode& gcode, const ArmModel& arm, const ArmCellOptions& options) {
  return Plan(gcode, arm, options, nullptr);
}

ArmReachabilityReport report_arm_reachability(const ParsedGcode& gcode, const ArmModel& arm,
                                              const ArmCellOptions& options) {
  ArmReachabilityReport report;
  const ArmTrajectory trajectory = Plan(gcode, arm, options, &report);
  report.points = trajectory.samples.size();
  for (const ArmUnreachable& stretch : report.unreachable) report.points += stretch.last_point - stretch.first_point + 1;
  report.lowest_manipulability = trajectory.lowest_manipulability;
  report.closest_limit_rad = 1e9;
  if (trajectory.samples.empty()) return report;
  report.q_min = report.q_max = trajectory.samples.front().q;
  for (const ArmSample& sample : trajectory.samples) {
    report.q_min = report.q_min.cwiseMin(sample.q);
    report.q_max = report.q_max.cwiseMax(sample.q);
  }
  for (std::size_t j = 0; j < arm.dof(); ++j) {
    const double clearance = std::min(report.q_min(j) - arm.joints()[j].lower_rad, arm.joints()[j].upper_rad - report.q_max(j));
    if (clearance < report.closest_limit_rad) {
      report.closest_limit_rad = clearance;
      report.closest_limit_joint = arm.joints()[j].name;
    }
  }
  return report;
}

Eigen::Isometry3d bed_pose_from_xyz_rpy(const double xyz_rpy[6]) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(xyz_rpy[0], xyz_rpy[1], xyz_rpy[2]);
  pose.linear() = (Eigen::AngleAxisd(xyz_rpy[5], Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(xyz_rpy[4], Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(xyz_rpy[3], Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  return pose;
}

}  // namespace nps
