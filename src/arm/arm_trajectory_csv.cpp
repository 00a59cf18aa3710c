// The arm trajectory as CSV: a two-line preamble of the frames, a header, a row per sample.
#include "nonplanar_slicer/arm/arm_trajectory_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace nps {

void write_arm_trajectory_csv(std::ostream& out, const ArmTrajectory& trajectory, const std::string& tip_link,
                              const Eigen::Isometry3d& bed_pose) {
  // URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll) (Eigen's eulerAngles picks other ranges).
  const Eigen::Matrix3d& r = bed_pose.linear();
  Eigen::Vector3d ypr(std::atan2(r(1, 0), r(0, 0)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0)),
                      std::atan2(r(2, 1), r(2, 2)));
  Eigen::Vector3d p = bed_pose.translation();
  // Rounding noise would print as "-0.000000".
  for (double* v : {&ypr(0), &ypr(1), &ypr(2), &p(0), &p(1), &p(2)}) {
    if (std::abs(*v) < 5e-7) *v = 0.0;
  }
  char line[256];
  std::snprintf(line, sizeof line, "# print_bed: %.6f %.6f %.6f %.6f %.6f %.6f\n", p.x(), p.y(), p.z(), ypr(2), ypr(1),
                ypr(0));
  out << "# tip: " << tip_link << "\n" << line << "time_s";
  for (const std::string& name : trajectory.joint_names) out << ',' << name;
  out << ",extruder_mm\n";
  for (const ArmSample& sample : trajectory.samples) {
    std::snprintf(line, sizeof line, "%.6f", sample.time_s);
    out << line;
    for (int j = 0; j < sample.q.size(); ++j) {
      std::snprintf(line, sizeof line, ",%.9f", sample.q(j));
      out << line;
    }
    std::snprintf(line, sizeof line, ",%.6f\n", sample.filament_mm);
    out << line;
  }
}

}  // namespace nps
