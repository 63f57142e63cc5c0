#include "core/pid.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace hst::core {

PidGains PaperPidGains() {
  PidGains g;
  g.kp_N_per_m = 10.0 * 100.0;    // 10 N/cm
  g.ki_N_per_m_s = 0.001 * 100.0;  // 0.001 N/(cm s)
  g.kd_Ns_per_m = 0.25 * 100.0;    // 0.25 N s/cm
  return g;
}

PidGains PaperPidGainsLiteralSi() {
  PidGains g;
  g.kp_N_per_m = 10.0;
  g.ki_N_per_m_s = 0.001;
  g.kd_Ns_per_m = 0.25;
  return g;
}

PidGains DefaultGuidancePidGains() {
  // tuned in tests/core/guidance_test.cpp and the simulated-Falcon guidance test: 1200 N/m and
  // 14 N s/m damp the 0.15 kg grip at zeta ~ 0.5 (fast, little overshoot once the hand adds its
  // own damping); the integral removes the steady pull of a resisting hand within ~1 s
  PidGains g;
  g.kp_N_per_m = 1200.0;
  g.ki_N_per_m_s = 400.0;
  g.kd_Ns_per_m = 14.0;
  g.integral_limit_N = 1.0;
  g.output_limit_N = 4.0;
  g.derivative_cutoff_Hz = 40.0;
  return g;
}

bool WithinStabilityLimits(const PidGains& gains, double max_stiffness_N_per_m, double max_damping_Ns_per_m) {
  return gains.kp_N_per_m <= max_stiffness_N_per_m && gains.kd_Ns_per_m <= max_damping_Ns_per_m;
}

PidGains ClampToStabilityLimits(PidGains gains, double max_stiffness_N_per_m, double max_damping_Ns_per_m) {
  gains.kp_N_per_m = std::min(gains.kp_N_per_m, max_stiffness_N_per_m);
  gains.kd_Ns_per_m = std::min(gains.kd_Ns_per_m, max_damping_Ns_per_m);
  return gains;
}

Pid::Pid(const PidGains& gains) { SetGains(gains); }

void Pid::SetGains(const PidGains& gains) {
  HST_ASSERT(gains.kp_N_per_m >= 0 && gains.ki_N_per_m_s >= 0 && gains.kd_Ns_per_m >= 0 &&
             "PID gains must be non-negative");
  HST_ASSERT(gains.integral_limit_N >= 0 && gains.output_limit_N >= 0 && "PID limits must be non-negative");
  HST_ASSERT(gains.derivative_cutoff_Hz > 0 && "the derivative filter needs a positive cut-off");
  gains_ = gains;
  integral_term_N_ = integral_term_N_.cwiseMax(-gains_.integral_limit_N).cwiseMin(gains_.integral_limit_N);
}

void Pid::Reset() {
  integral_term_N_.setZero();
  y_dot_filtered_.setZero();
  has_previous_ = false;
}

Eigen::Vector3d Pid::Update(const Eigen::Vector3d& r, const Eigen::Vector3d& r_dot, const Eigen::Vector3d& y,
                            double dt_s) {
  HST_ASSERT(dt_s > 0 && "PID step needs a positive dt");
  // filtered derivative of the measurement: exact discretisation of a first-order low-pass
  if (has_previous_) {
    const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * gains_.derivative_cutoff_Hz * dt_s);
    y_dot_filtered_ += alpha * ((y - y_previous_) / dt_s - y_dot_filtered_);
  }
  y_previous_ = y;
  has_previous_ = true;

  const Eigen::Vector3d e = r - y;
  const Eigen::Vector3d pd = gains_.kp_N_per_m * e + gains_.kd_Ns_per_m * (r_dot - y_dot_filtered_);
  const double limit = gains_.output_limit_N;
  Eigen::Vector3d u;
  for (int i = 0; i < 3; ++i) {
    // conditional integration: hold the integral while the output saturates the same way
    const double candidate = integral_term_N_[i] + gains_.ki_N_per_m_s * e[i] * dt_s;
    const double unclamped = pd[i] + candidate;
    const bool pushing_further = (unclamped > limit && e[i] > 0) || (unclamped < -limit && e[i] < 0);
    if (!pushing_further) {
      integral_term_N_[i] = std::clamp(candidate, -gains_.integral_limit_N, gains_.integral_limit_N);
    }
    u[i] = std::clamp(pd[i] + integral_term_N_[i], -limit, limit);
  }
  return u;
}

}  // namespace hst::core
