// Heater: a hotend or bed whose temperature moves toward its target at a fixed rate.
#pragma once

namespace nps::virtual_printer {

// Room temperature, where a switched-off heater settles.
constexpr double kAmbientCelsius = 20.0;

class Heater {
 public:
  // 'rate_c_per_s' <= 0 means the heater reaches any target at once.
  explicit Heater(double rate_c_per_s) : rate_c_per_s_(rate_c_per_s) {}

  void set_target(double celsius, double now_s);
  // Moves the temperature on to 'now_s'.
  void update(double now_s);
  double temperature() const { return temperature_; }
  double target() const { return target_; }
  // Marlin's heater power (0..127): full while below the target, off otherwise.
  int power() const;
  // True once the temperature is within a degree of the target (below or, with
  // 'also_when_cooling', above it too); a target of 0 (off) never makes anyone wait.
  bool reached(bool also_when_cooling) const;

 private:
  double rate_c_per_s_;
  double temperature_ = kAmbientCelsius;
  double target_ = 0.0;
  double updated_s_ = 0.0;
};

}  // namespace nps::virtual_printer
