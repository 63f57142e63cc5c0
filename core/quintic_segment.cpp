#include "core/quintic_segment.h"

#include <algorithm>

#include "core/error.h"

namespace hst::core {

QuinticSegment::QuinticSegment(double x0, double v0, double a0, double x1, double v1, double a1,
                               double duration_s)
    : duration_s_(duration_s) {
  HST_ASSERT(duration_s > 0.0 && "a quintic segment needs a positive duration");
  const double T = duration_s, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  // the standard closed form of the six boundary conditions
  c_[0] = x0;
  c_[1] = v0;
  c_[2] = 0.5 * a0;
  c_[3] = (20 * (x1 - x0) - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T2) / (2 * T3);
  c_[4] = (30 * (x0 - x1) + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T2) / (2 * T4);
  c_[5] = (12 * (x1 - x0) - 6 * (v1 + v0) * T - (a0 - a1) * T2) / (2 * T5);
}

double QuinticSegment::Clamp(double t_s) const { return std::clamp(t_s, 0.0, duration_s_); }

double QuinticSegment::Position(double t_s) const {
  const double t = Clamp(t_s);
  return c_[0] + t * (c_[1] + t * (c_[2] + t * (c_[3] + t * (c_[4] + t * c_[5]))));
}

double QuinticSegment::Velocity(double t_s) const {
  const double t = Clamp(t_s);
  return c_[1] + t * (2 * c_[2] + t * (3 * c_[3] + t * (4 * c_[4] + t * 5 * c_[5])));
}

double QuinticSegment::Acceleration(double t_s) const {
  const double t = Clamp(t_s);
  return 2 * c_[2] + t * (6 * c_[3] + t * (12 * c_[4] + t * 20 * c_[5]));
}

double MinJerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

double MinJerkRate(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 30.0 * u * u * (1.0 - u) * (1.0 - u);
}

double MinJerkAccel(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
}

double MinJerkIntegral(double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double u4 = u * u * u * u;
  return u4 * (2.5 + u * (-3.0 + u));
}

}  // namespace hst::core
