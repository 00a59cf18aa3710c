// The arm cell's trajectory judged by the test's own DH forward kinematics: the tip on the
// toolpath, joints within their limits and speeds, the filament per millimetre of the G-code.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "arm/ur5e_dh.hpp"
#include "nonplanar_slicer/arm/arm_collision.hpp"
#include "nonplanar_slicer/arm/arm_trajectory.hpp"
#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "support/mesh_models.hpp"
#include "support/temp_folder.hpp"

namespace nps {
namespace {

const std::string kArmUrdf = std::string(NPS_SOURCE_DIR) + "/urdf/ur5e_extruder.urdf";

// A sliced job: its G-code and the arm's timed trajectory for it.
struct Job {
  ParsedGcode gcode;
  ArmTrajectory trajectory;
};

ArmCellOptions CellOptions() {
  ArmCellOptions options;
  options.bed_pose = Eigen::Isometry3d(Eigen::Translation3d(0.3, -0.1, 0.0));
  return options;
}

// Slices 'mesh_path' with the CLI and plans the arm's trajectory for the G-code.
std::shared_ptr<Job> SliceAndPlan(const std::string& mesh_path) {
  static testing::TempFolder folder;
  const std::string gcode_path = folder.file("job.gcode");
  const std::string command = std::string(NPS_CLI) + " " + mesh_path + " -q -o " + gcode_path +
                              " --set layer_height_mm=0.3 --set first_layer_height_mm=0.3 > /dev/null";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("slicing failed: " + command);
  auto job = std::make_shared<Job>();
  std::ifstream in(gcode_path);
  job->gcode = read_gcode(in, gcode_path);
  const ArmModel arm = ArmModel::from_file(kArmUrdf, "base_link", "nozzle_tip");
  job->trajectory = plan_arm_path(job->gcode, arm, CellOptions());
  apply_time_law(arm, CellOptions(), &job->trajectory);
  return job;
}

const Job& QuarterSphere() {
  static std::shared_ptr<Job> job = SliceAndPlan(std::string(NPS_SOURCE_DIR) + "/models/quarter_sphere.stl");
  return *job;
}

const Job& SinCosWaves() {
  static testing::TempFolder folder;
  static std::shared_ptr<Job> job = [] {
    const std::string path = folder.file("sincos_waves.stl");
    write_stl(models::make_sincos_waves(40.0, 4.0, 10.0, 40.0, 80), path);
    return SliceAndPlan(path);
  }();
  return *job;
}

double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

Eigen::Vector3d DhTipInBedMm(const Eigen::VectorXd& q) {
  return (CellOptions().bed_pose.inverse() * testing::DhTipPose(q)).translation() * 1e3;
}

class ArmJobs : public ::testing::TestWithParam<const char*> {
 protected:
  const Job& job() const { return std::string(GetParam()) == "quarter_sphere" ? QuarterSphere() : SinCosWaves(); }
};

// Every point, and the joint-space midpoint between points (what a controller's interpolation
// passes through), puts the tip within 0.05 mm of the G-code's move and the tool within 0.5 deg
// of vertical.
TEST_P(ArmJobs, TipFollowsEveryMoveOfTheGcode) {
  const auto& moves = job().gcode.moves;
  std::map<int, const GcodeMove*> move_of_line;
  for (const GcodeMove& move : moves) move_of_line[move.line] = &move;
  const auto& samples = job().trajectory.samples;
  ASSERT_GT(samples.size(), 1000u);
  const Eigen::Matrix3d bed_rotation = CellOptions().bed_pose.linear();
  double worst_mm = 0.0, worst_deg = 0.0;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const GcodeMove* move = move_of_line.at(samples[k].gcode_line);
    const Eigen::Vector3d tip = DhTipInBedMm(samples[k].q);
    const Eigen::Vector3d middle = DhTipInBedMm(0.5 * (samples[k].q + samples[k - 1].q));
    const Eigen::Vector3d from = samples[k - 1].tip_mm;  // travels into a move start where the last ended
    const double off_mm = std::max(DistanceToSegment(tip, move->from, move->to),
                                   DistanceToSegment(middle, from, samples[k].tip_mm));
    const Eigen::Vector3d axis = testing::DhTipPose(samples[k].q).linear().col(2);
    const double tilt_deg = std::acos(std::clamp(axis.dot(bed_rotation.col(2)), -1.0, 1.0)) * 180.0 / M_PI;
    worst_mm = std::max(worst_mm, off_mm);
    worst_deg = std::max(worst_deg, tilt_deg);
    ASSERT_LT(off_mm, 0.05) << "G-code line " << samples[k].gcode_line << ", point " << k;
    ASSERT_LT(tilt_deg, 0.5) << "G-code line " << samples[k].gcode_line << ", point " << k;
  }
  // Each move's end is a point of the trajectory: nothing of the G-code is skipped.
  std::size_t k = 0;
  for (const GcodeMove& move : moves) {
    if (move.length_mm() == 0.0) continue;
    while (k < samples.size() && (samples[k].tip_mm - move.to).norm() > 1e-9) ++k;
    ASSERT_LT(k, samples.size()) << "the end of G-code line " << move.line << " is no point of the trajectory";
  }
  std::printf("[ worst ] %.5f mm off the path, %.4f deg off vertical over %zu points\n", worst_mm, worst_deg,
              samples.size());
}

// Joints stay within the data sheet's range; no joint moves further in a step than its velocity
// limit allows in that step's time, and velocities change no faster than the acceleration limit.
TEST_P(ArmJobs, JointsHoldLimitsSpeedsAndAccelerations) {
  const auto& samples = job().trajectory.samples;
  const double accel = CellOptions().max_joint_acceleration_rad_s2;
  Eigen::VectorXd previous_velocity = Eigen::VectorXd::Zero(6);
  double previous_dt = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    for (int j = 0; j < 6; ++j) {
      ASSERT_LE(std::abs(samples[k].q(j)), testing::kUr5eLimit[j]) << "joint " << j << " at point " << k;
    }
    if (k == 0) continue;
    const double dt = samples[k].time_s - samples[k - 1].time_s;
    ASSERT_GT(dt, 0.0) << "point " << k;
    const Eigen::VectorXd step = samples[k].q - samples[k - 1].q;
    for (int j = 0; j < 6; ++j) {
      ASSERT_LE(std::abs(step(j)), testing::kUr5eVelocity * dt * (1 + 1e-9)) << "joint " << j << " at point " << k;
    }
    const Eigen::VectorXd velocity = step / dt;
    const double allowed = accel * 0.5 * (dt + previous_dt) * (1 + 1e-6);
    ASSERT_LE((velocity - previous_velocity).cwiseAbs().maxCoeff(), allowed) << "point " << k;
    previous_velocity = velocity;
    previous_dt = dt;
  }
  ASSERT_LE(previous_velocity.cwiseAbs().maxCoeff(), accel * 0.5 * previous_dt * (1 + 1e-6)) << "the stop at the end";
}

// The tool never runs faster than the G-code's feed, and runs at it on most of the path: the
// arm is slower only where its joints need it.
TEST_P(ArmJobs, TipKeepsToTheGcodesFeed) {
  const auto& samples = job().trajectory.samples;
  double path_mm = 0.0, at_feed_mm = 0.0;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const double length = (DhTipInBedMm(samples[k].q) - DhTipInBedMm(samples[k - 1].q)).norm();
    if (length < 0.05) continue;  // retracts on the spot, and the tip error's scale
    const double speed = length / (samples[k].time_s - samples[k - 1].time_s);
    ASSERT_LE(speed, samples[k].feed_mm_s * 1.01) << "G-code line " << samples[k].gcode_line;
    path_mm += length;
    if (speed >= 0.99 * samples[k].feed_mm_s) at_feed_mm += length;
  }
  std::printf("[ feed  ] %.1f %% of %.0f mm of path at the G-code's feed\n", 100.0 * at_feed_mm / path_mm, path_mm);
  EXPECT_GT(at_feed_mm, 0.5 * path_mm);
}

// On every extruding move of the G-code, the filament pushed per millimetre of the tip's real
// path (the DH forward kinematics of the joints) is the G-code's within 1 %, and never outruns
// the tip in between: it is keyed to the path, not to the clock.
TEST_P(ArmJobs, FilamentPerMillimetreIsTheGcodes) {
  std::map<int, const GcodeMove*> move_of_line;
  for (const GcodeMove& move : job().gcode.moves) move_of_line[move.line] = &move;
  const auto& samples = job().trajectory.samples;
  std::map<int, std::pair<double, double>> filament_and_length;  // per G-code line
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const GcodeMove* move = move_of_line.at(samples[k].gcode_line);
    if (!move->is_extrusion) continue;
    const double length = (DhTipInBedMm(samples[k].q) - DhTipInBedMm(samples[k - 1].q)).norm();
    const double filament = samples[k].filament_mm - samples[k - 1].filament_mm;
    filament_and_length[move->line].first += filament;
    filament_and_length[move->line].second += length;
  }
  std::size_t checked = 0;
  for (const auto& [line, fl] : filament_and_length) {
    const GcodeMove* move = move_of_line.at(line);
    if (move->length_mm() < 0.2) continue;  // 0.05 mm of tip error is more than 1 % of less
    const double expected = move->filament_mm() / move->length_mm();
    const double got = fl.first / fl.second;
    ASSERT_NEAR(got, expected, 0.01 * expected) << "G-code line " << line;
    ++checked;
  }
  EXPECT_GT(checked, 500u);
}

// A sliced part prints without the arm's links touching it (the hotend is the slicer's head
// check's): the check does not refuse what the arm can print.
TEST_P(ArmJobs, ArmLinksClearTheirOwnPrint) {
  const ArmModel arm = ArmModel::from_file(kArmUrdf, "base_link", "nozzle_tip");
  const auto hit = find_arm_collision(job().gcode, job().trajectory, arm, CellOptions(), ArmCollisionOptions{});
  EXPECT_FALSE(hit.has_value()) << hit->link << " at G-code line " << hit->gcode_line;
}

INSTANTIATE_TEST_SUITE_P(SlicedModels, ArmJobs, ::testing::Values("quarter_sphere", "sincos_waves"));

// G-code that the test writes: three moves near the bed's middle, then line 6 leaves for a point
// 900 mm away, past the UR5e's 850 mm reach.
std::string GcodeLeavingTheWorkspace() {
  return "G90\nM83\nG1 X100 Y100 Z0.3 F3000\nG1 X110 Y100 E0.5 F1200\nG1 X110 Y110 E0.5\nG1 X900 Y100 E0.5\n";
}

TEST(ArmRefusal, PointOutsideTheWorkspaceIsRefusedNamingLineAndPoint) {
  const ArmModel arm = ArmModel::from_file(kArmUrdf, "base_link", "nozzle_tip");
  const ParsedGcode gcode = read_gcode_text(GcodeLeavingTheWorkspace());
  try {
    plan_arm_path(gcode, arm, CellOptions());
    FAIL() << "a point 900 mm out was planned";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("G-code line 6"), std::string::npos) << message;
    EXPECT_NE(message.find("point ("), std::string::npos) << message;
    EXPECT_NE(message.find("workspace"), std::string::npos) << message;
  }
}

TEST(ArmRefusal, PartPlacedOutOfReachIsRefusedAtItsFirstPoint) {
  const ArmModel arm = ArmModel::from_file(kArmUrdf, "base_link", "nozzle_tip");
  ArmCellOptions options = CellOptions();
  options.bed_pose = Eigen::Isometry3d(Eigen::Translation3d(1.0, 0.0, 0.0));  // 1.1 m away
  const ParsedGcode gcode = read_gcode_text(GcodeLeavingTheWorkspace());
  try {
    plan_arm_path(gcode, arm, options);
    FAIL() << "a bed 1 m away was planned";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point ("), std::string::npos) << e.what();
  }
}

// Where the wrist passes over the base's axis the shoulder is singular and the base joint
// would spin: a path straight across it is refused at that line, not turned into a spin.
TEST(ArmRefusal, PathAcrossTheShoulderSingularityIsRefused) {
  const ArmModel arm = ArmModel::from_file(kArmUrdf, "base_link", "nozzle_tip");
  ArmCellOptions options = CellOptions();
  options.bed_pose = Eigen::Isometry3d(Eigen::Translation3d(-0.1, -0.3, 0.2));
  // Line 3 travels to (0.25, 0, 0.25) m in the base frame, clear of its axis; line 4 prints
  // along the base's x axis to (-0.1, 0, 0.25) m, across it.
  const ParsedGcode gcode = read_gcode_text("G90\nM83\nG1 X350 Y300 Z50 F3000\nG1 X0 Y300 E1 F1200\n");
  try {
    plan_arm_path(gcode, arm, options);
    FAIL() << "a path across the base's axis was planned";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("G-code line 4"), std::string::npos) << message;
    EXPECT_TRUE(message.find("jump") != std::string::npos || message.find("singularity") != std::string::npos)
        << message;
  }
}

// The report of a whole job goes on past the first refusal: a stretch out of reach (lines 6
// and 7 go out to 1.2 m and back), line 8 in reach again, then lines 9 and 10 out to 1 m and back.
TEST(ArmReport, ListsEveryStretchOutOfReachAndGoesOn) {
  const ArmModel arm = ArmModel::from_file(kArmUrdf, "base_link", "nozzle_tip");
  const std::string gcode = GcodeLeavingTheWorkspace() + "G1 X110 Y110 F6000\nG1 X120 Y110 E0.5 F1200\n" +
                            "G1 X120 Y1100 F6000\nG1 X120 Y110\n";
  const ArmReachabilityReport report = report_arm_reachability(read_gcode_text(gcode), arm, CellOptions());
  ASSERT_FALSE(report.reachable());
  bool first_out = false, second_out = false;
  for (const ArmUnreachable& stretch : report.unreachable) {
    const bool first = stretch.first_line >= 6 && stretch.last_line <= 7;
    const bool second = stretch.first_line >= 9 && stretch.last_line <= 10;
    EXPECT_TRUE(first || second) << "lines " << stretch.first_line << "-" << stretch.last_line << ": "
                                 << stretch.reason;
    first_out |= first;
    second_out |= second;
  }
  EXPECT_TRUE(first_out && second_out);
  EXPECT_EQ(report.unreachable.front().first_line, 6);
  EXPECT_GT(report.lowest_manipulability, CellOptions().min_manipulability);
  const ArmReachabilityReport clean =
      report_arm_reachability(read_gcode_text("G90\nM83\nG1 X100 Y100 Z0.3 F3000\nG1 X110 Y100 E0.5\n"), arm, CellOptions());
  EXPECT_TRUE(clean.reachable());
  EXPECT_GT(clean.closest_limit_rad, 0.0);
}

// The CLI writes the frames, the header and one row per point, and exits 1 on a refusal.
TEST(ArmCli, WritesCsvWithFramesHeaderAndRows) {
  testing::TempFolder folder;
  const std::string gcode = folder.write("job.gcode", "G90\nM83\nG1 X100 Y100 Z0.3 F3000\nG1 X110 Y100 E0.5 F1200\n");
  const std::string csv = folder.file("job.csv");
  const std::string command = std::string(NPS_ARM_CLI) + " " + gcode + " --arm " + kArmUrdf +
                              " --bed-pose 0.3 -0.1 0 0 0 0.1 -o " + csv + " -q";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# tip: nozzle_tip");
  std::getline(in, line);
  EXPECT_EQ(line, "# print_bed: 0.300000 -0.100000 0.000000 0.000000 0.000000 0.100000");
  std::getline(in, line);
  EXPECT_EQ(line, "time_s,shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,"
                  "wrist_3_joint,extruder_mm");
  int rows = 0;
  double last_filament = 0.0;
  while (std::getline(in, line)) {
    ++rows;
    last_filament = std::stod(line.substr(line.rfind(',') + 1));
  }
  EXPECT_GT(rows, 10);  // 10 mm of extrusion at 1 mm steps, and the travel before
  EXPECT_NEAR(last_filament, 0.5, 1e-6);
  const std::string far = folder.write("far.gcode", GcodeLeavingTheWorkspace());
  const std::string refused = std::string(NPS_ARM_CLI) + " " + far + " --arm " + kArmUrdf + " -o " + csv + " 2>/dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(refused.c_str())), 1);
}

}  // namespace
}  // namespace nps
