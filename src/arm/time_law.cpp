// The time law of an arm trajectory: every step at the G-code's feed where the joints allow it,
// slower where a joint's velocity or acceleration limit needs it, at rest at both ends.
#include <algorithm>
#include <cmath>

#include "nonplanar_slicer/arm/arm_trajectory.hpp"
#include "nonplanar_slicer/common/error.hpp"

namespace nps {
namespace {

// Whether joint accelerations between a step of 'dq_a' in 'dt_a' and the next of 'dq_b' in 'dt_b'
// stay within 'accel' (the velocity change over the time between the steps' middles).
bool AccelerationHolds(const Eigen::VectorXd& dq_a, double dt_a, const Eigen::VectorXd& dq_b, double dt_b,
                       double accel) {
  const double va_scale = dt_a > 0.0 ? 1.0 / dt_a : 0.0;
  const double vb_scale = dt_b > 0.0 ? 1.0 / dt_b : 0.0;
  const double allowed = accel * 0.5 * (dt_a + dt_b);
  return ((dq_b * vb_scale - dq_a * va_scale).cwiseAbs().array() <= allowed * (1.0 + 1e-9)).all();
}

// The smallest 'dt' >= '*dt' (by steps of 2 %, then halving back) with the acceleration holding
// against the fixed neighbour step ('dq_fixed' in 'dt_fixed').
void StretchUntilHolds(const Eigen::VectorXd& dq_fixed, double dt_fixed, const Eigen::VectorXd& dq, double* dt,
                       double accel, bool fixed_first) {
  auto holds = [&](double t) {
    return fixed_first ? AccelerationHolds(dq_fixed, dt_fixed, dq, t, accel)
                       : AccelerationHolds(dq, t, dq_fixed, dt_fixed, accel);
  };
  if (holds(*dt)) return;
  double low = *dt, high = *dt * 1.02;
  while (!holds(high)) {
    low = high;
    high *= 1.02;
  }
  for (int i = 0; i < 20; ++i) {
    const double mid = 0.5 * (low + high);
    (holds(mid) ? high : low) = mid;
  }
  *dt = high;
}

}  // namespace

void apply_time_law(const ArmModel& arm, const ArmCellOptions& options, ArmTrajectory* trajectory) {
  std::vector<ArmSample>& samples = trajectory->samples;
  if (samples.empty()) return;
  const double accel = options.max_joint_acceleration_rad_s2;
  if (!(accel > 0.0)) throw InputError("arm trajectory: max_joint_acceleration_rad_s2 must be > 0");
  const std::size_t n = samples.size();
  // Step k runs from sample k-1 to sample k (k >= 1); dq[0] and dt[0] stand for the rest before.
  std::vector<Eigen::VectorXd> dq(n + 1, Eigen::VectorXd::Zero(arm.dof()));
  std::vector<double> dt(n + 1, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    dq[k] = samples[k].q - samples[k - 1].q;
    const double tip_mm = (samples[k].tip_mm - samples[k - 1].tip_mm).norm();
    const double filament_mm = std::abs(samples[k].filament_mm - samples[k - 1].filament_mm);
    const double feed = samples[k].feed_mm_s;
    if (!(feed > 0.0) && (tip_mm > 0.0 || filament_mm > 0.0)) {
      throw InputError("arm trajectory: G-code line " + std::to_string(samples[k].gcode_line) +
                       " has no feed rate; every move needs one to be timed");
    }
    // The G-code's time: the tip's path, or the filament's for a retract on the spot.
    double t = (tip_mm > 0.0 ? tip_mm : filament_mm) / std::max(feed, 1e-12);
    for (std::size_t j = 0; j < arm.dof(); ++j) {
      t = std::max(t, std::abs(dq[k](j)) / arm.joints()[j].max_velocity_rad_s);
    }
    dt[k] = std::max(t, 1e-6);  // a step of no time would leave the stretch nothing to grow
  }
  // Step n (from the last sample to rest) has no motion: dq[n] = 0, dt[n] = 0.
  // Backward: slow the steps before a deceleration the joints cannot make in time.
  for (std::size_t k = n; k >= 2; --k) StretchUntilHolds(dq[k], dt[k], dq[k - 1], &dt[k - 1], accel, false);
  // Forward: slow the steps of an acceleration. Each stretch changes only the step ahead, and
  // a longer last step only eases the stop at the end, so after this pass every pair holds.
  for (std::size_t k = 1; k < n; ++k) StretchUntilHolds(dq[k - 1], dt[k - 1], dq[k], &dt[k], accel, true);
  samples[0].time_s = 0.0;
  for (std::size_t k = 1; k < n; ++k) samples[k].time_s = samples[k - 1].time_s + dt[k];
}

std::vector<Eigen::VectorXd> sample_velocities(const ArmTrajectory& trajectory) {
  const std::vector<ArmSample>& s = trajectory.samples;
  std::vector<Eigen::VectorXd> velocities(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    velocities[k] = Eigen::VectorXd::Zero(s[k].q.size());
    if (k == 0 || k + 1 == s.size()) continue;
    const double before = s[k].time_s - s[k - 1].time_s, after = s[k + 1].time_s - s[k].time_s;
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(s[k].q.size());
    int count = 0;
    if (before > 0.0) sum += (s[k].q - s[k - 1].q) / before, ++count;
    if (after > 0.0) sum += (s[k + 1].q - s[k].q) / after, ++count;
    if (count > 0) velocities[k] = sum / count;
  }
  return velocities;
}

}  // namespace nps
