// A job's G-code as the joint trajectory of a serial arm that carries the extruder: the tool tip
// sampled along every move, inverse kinematics seeded from the sample before, a time law within
// the joints' limits, and the filament keyed to the path so it follows the tool's real speed.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "nonplanar_slicer/arm/arm_model.hpp"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"

namespace nps {

struct ArmCellOptions {
  // Pose of print_bed (the G-code origin) in the arm's base frame; metres.
  Eigen::Isometry3d bed_pose = Eigen::Isometry3d(Eigen::Translation3d(0.3, -0.1, 0.0));
  double max_step_mm = 1.0;  // tip samples along each move; the controller interpolates in
                             // joint space between them (a chord of 1 mm strays < 0.01 mm)
  // A joint that turns more than this from one sample to the next has jumped (a branch flip
  // of the IK, or a pass through a singularity): the job is refused.
  double max_joint_step_rad = 0.05;
  // Yoshikawa manipulability (m and rad) the arm keeps: below it the tip is too near a
  // singularity (the joints would race for a small tip motion) and the job is refused. Below
  // twice it the IK turns the tool about its own axis, 'tool_turn_step_deg' per sample at most,
  // to the better side.
  double min_manipulability = 0.002;
  double tool_turn_step_deg = 1.0;
  // Joint values are kept this far inside the URDF's limits when the tool can turn away.
  double limit_margin_rad = 0.1;
  // The URDF has no acceleration limit: the same one for every joint (UR's default for joint
  // moves is 1.4 rad/s^2; the data sheet allows far more).
  double max_joint_acceleration_rad_s2 = 2.0;
  // Where the IK starts at the first point (size = the arm's dof): the arm turned towards +x
  // (a UR's links point along -x at 0), elbow up, the tool down. The solver stays near it, so
  // a home facing away from the bed finds no solution for points it could reach.
  Eigen::VectorXd home = (Eigen::VectorXd(6) << 3.1416, -1.9, 1.9, -1.57, -1.57, 0.0).finished();
};

// One point of the trajectory: where the joints are, where the tip is and how much filament
// has gone in by then.
struct ArmSample {
  Eigen::VectorXd q;               // rad (the chain's joints, ArmModel::joints() order)
  Vec3 tip_mm = Vec3::Zero();      // where the tip should be, print_bed frame
  double tool_turn_rad = 0.0;      // the tool's turn about its own axis
  double filament_mm = 0.0;        // filament pushed since the start of the job
  double feed_mm_s = 0.0;          // the G-code's speed for the step into this sample
  int gcode_line = 0;              // the G-code line of that step (0 for the first point)
  double time_s = 0.0;             // set by apply_time_law
  double manipulability = 0.0;
};

struct ArmTrajectory {
  std::vector<std::string> joint_names;
  std::vector<ArmSample> samples;
  double lowest_manipulability = 0.0;
};

// Samples every move of 'gcode' (at most options.max_step_mm apart) and solves the arm's IK at
// each, in print order; times are left 0. Throws InputError, before anything would move, for a
// point the arm cannot reach, reaches only outside its joint limits, too near a singularity, or
// only with a joint jump; the message names the G-code line, the point (bed frame, mm) and why.
ArmTrajectory plan_arm_path(const ParsedGcode& gcode, const ArmModel& arm, const ArmCellOptions& options);

// A stretch of consecutive samples the arm cannot follow, and why (the first one's reason).
struct ArmUnreachable {
  int first_line = 0, last_line = 0;      // G-code lines
  std::size_t first_point = 0, last_point = 0;  // sample indices
  Vec3 first_tip_mm = Vec3::Zero();       // print_bed frame
  std::string reason;                     // plan_arm_path's refusal there
};

// What the arm makes of a whole job: every stretch it cannot follow (empty: it can follow it
// all), and over what it can follow, the lowest manipulability, each joint's range and the
// joint that comes closest to its limits.
struct ArmReachabilityReport {
  std::vector<ArmUnreachable> unreachable;
  std::size_t points = 0;
  double lowest_manipulability = 0.0;
  Eigen::VectorXd q_min, q_max;  // rad, per joint
  double closest_limit_rad = 0.0;
  std::string closest_limit_joint;
  bool reachable() const { return unreachable.empty(); }
};

// Plans like plan_arm_path but goes on past a refused point (the next point starts afresh from
// the home pose) and reports every stretch it had to refuse.
ArmReachabilityReport report_arm_reachability(const ParsedGcode& gcode, const ArmModel& arm,
                                              const ArmCellOptions& options);

// Times 'trajectory': each step at most at its G-code feed, slower where a joint's velocity
// limit or the acceleration limit needs it; starts and ends at rest. The filament of every
// sample is fixed to the path, so its rate follows the tool's actual speed.
void apply_time_law(const ArmModel& arm, const ArmCellOptions& options, ArmTrajectory* trajectory);

// The time law's joint velocity at each sample (rad/s; the mean of the steps on either side,
// 0 at both ends): what a trajectory point's velocities carry for a cubic interpolation.
std::vector<Eigen::VectorXd> sample_velocities(const ArmTrajectory& trajectory);

// Bed pose from x y z (m) and roll pitch yaw (rad, fixed axes x, y, z as in URDF).
Eigen::Isometry3d bed_pose_from_xyz_rpy(const double xyz_rpy[6]);

}  // namespace nps
