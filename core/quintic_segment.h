// Quintic polynomial segments: smooth point-to-point moves with given end positions,
// velocities and accelerations (minimum jerk when both ends are at rest).
#pragma once

#include <array>

namespace hst::core {

class QuinticSegment {
 public:
  QuinticSegment() = default;
  // x(0) = x0, x'(0) = v0, x''(0) = a0 and the same for x1, v1, a1 at t = duration (> 0)
  QuinticSegment(double x0, double v0, double a0, double x1, double v1, double a1, double duration_s);

  // position, velocity and acceleration at t, clamped to [0, duration]
  double Position(double t_s) const;
  double Velocity(double t_s) const;
  double Acceleration(double t_s) const;
  double duration_s() const { return duration_s_; }

 private:
  double Clamp(double t_s) const;
  std::array<double, 6> c_{};  // x(t) = sum c_i t^i
  double duration_s_ = 1.0;
};

// minimum-jerk blend s(u) = 10u^3 - 15u^4 + 6u^5 on u in [0, 1] (clamped), and its derivatives in u
double MinJerk(double u);
double MinJerkRate(double u);
double MinJerkAccel(double u);
// integral of s over [0, u]
double MinJerkIntegral(double u);

}  // namespace hst::core
