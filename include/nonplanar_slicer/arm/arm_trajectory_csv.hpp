// The arm trajectory as CSV for planning a job offline (nps_arm_trajectory).
#pragma once

#include <ostream>

#include "nonplanar_slicer/arm/arm_trajectory.hpp"

namespace nps {

// Writes '# tip: LINK', '# print_bed: x y z roll pitch yaw' (m, rad, in the arm's base frame),
// the header 'time_s,<joint names>,extruder_mm' and one row per sample of 'trajectory'
// (joints in rad, the filament pushed since the start in mm).
void write_arm_trajectory_csv(std::ostream& out, const ArmTrajectory& trajectory, const std::string& tip_link,
                              const Eigen::Isometry3d& bed_pose);

}  // namespace nps
