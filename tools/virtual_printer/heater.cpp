// Heater: linear heating and cooling toward the target.
#include "virtual_printer/heater.hpp"

#include <algorithm>
#include <cmath>

namespace nps::virtual_printer {

namespace {
constexpr double kReachedWindowC = 1.0;
}

void Heater::set_target(double celsius, double now_s) {
  update(now_s);
  target_ = std::max(0.0, celsius);
  if (rate_c_per_s_ <= 0) update(now_s);
}

void Heater::update(double now_s) {
  const double goal = target_ > 0 ? target_ : kAmbientCelsius;
  if (rate_c_per_s_ <= 0) {
    temperature_ = goal;
  } else if (now_s > updated_s_ && updated_s_ > 0) {
    const double step = (now_s - updated_s_) * rate_c_per_s_;
    temperature_ = temperature_ < goal ? std::min(goal, temperature_ + step) : std::max(goal, temperature_ - step);
  }
  updated_s_ = std::max(updated_s_, now_s);
}

int Heater::power() const { return target_ > 0 && temperature_ < target_ - kReachedWindowC ? 127 : 0; }

bool Heater::reached(bool also_when_cooling) const {
  if (target_ <= 0) return true;
  if (temperature_ < target_ - kReachedWindowC) return false;
  return !also_when_cooling || temperature_ <= target_ + kReachedWindowC;
}

}  // namespace nps::virtual_printer
