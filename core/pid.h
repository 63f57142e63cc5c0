// A three-axis PID position controller for haptic guidance: force on the grip from the error
// between a set-point and the measured grip position, each axis independent.
//
//   u = Kp e + Ki ∫e dt + Kd (r_dot - y_dot_filtered),   e = r - y
//
// The derivative acts on a low-pass-filtered finite difference of the *measurement* plus the
// reference's own rate (known analytically from the trajectory), so a step in the set-point never
// kicks the output and encoder quantisation is smoothed before it is amplified by Kd.
// Anti-windup: the integral term is clamped to integral_limit_N and stops growing while the output
// saturates in the direction of the error. The output is clamped per axis to output_limit_N.
//
// Units (SI): positions m, velocities m/s, force N, gains N/m, N/(m s), N s/m.
#pragma once

#include <Eigen/Core>

namespace hst::core {

// clang-format off
struct PidGains {
  double kp_N_per_m = 0.0;             // stiffness of the virtual spring to the set-point
  double ki_N_per_m_s = 0.0;           // integral gain
  double kd_Ns_per_m = 0.0;            // damping on the velocity error
  double integral_limit_N = 1.0;       // |integral term| per axis never exceeds this (anti-windup)
  double output_limit_N = 4.0;         // |output| per axis never exceeds this
  double derivative_cutoff_Hz = 40.0;  // first-order low-pass on the measured velocity
};
// clang-format on

// The paper's gains (Tonggoed & Charoenseang 2013, Sec. III.E: Kp = 10, Ki = 0.001, Kd = 0.25,
// Ziegler-Nichols tuned, HDAL SDK), read as newtons per CENTIMETRE of error:
//   Kp = 10 N/cm = 1000 N/m,  Ki = 0.001 N/(cm s) = 0.1 N/(m s),  Kd = 0.25 N s/cm = 25 N s/m.
// Why centimetres: read in metres (HDAL's native unit) Kp = 10 N/m gives 0.1 N for a 1 cm error,
// less than the friction and weight of the Falcon's grip, so the Falcon could not have moved
// itself along the reproduction as Sec. IV.B reports; the trajectory plots (Fig. 10) span about
// +-2 units, i.e. centimetres of a 10 cm workspace; and 1000 N/m with 25 N s/m is close to
// critically damped for a grip of about 0.15 kg (zeta ~ 1), which is what Ziegler-Nichols tuning
// followed by hand adjustment tends to end at. Kd = 25 N s/m is above CHAI3D's Falcon damping
// limit (20 N s/m): ClampToStabilityLimits brings it to 20 when it drives a device.
PidGains PaperPidGains();

// the same numbers read literally as SI (N/m, N/(m s), N s/m): too weak to move a Falcon; kept so
// the study can show why the centimetre reading is the one that works
PidGains PaperPidGainsLiteralSi();

// the default: tuned on the simulated Falcon (devices/simulated_falcon.h, 0.15 kg grip) for tight
// tracking at gesture speeds, inside CHAI3D's Falcon stability limits (K <= 3000 N/m,
// B <= 20 N s/m) with a margin for the real device's friction and delay
PidGains DefaultGuidancePidGains();

// true when kp and kd are within a device's virtual-spring and virtual-damper limits
bool WithinStabilityLimits(const PidGains& gains, double max_stiffness_N_per_m, double max_damping_Ns_per_m);
// kp and kd clamped to the limits (other fields unchanged)
PidGains ClampToStabilityLimits(PidGains gains, double max_stiffness_N_per_m, double max_damping_Ns_per_m);

// independent PID per axis; allocation-free, one Update per servo tick
class Pid {
 public:
  explicit Pid(const PidGains& gains = DefaultGuidancePidGains());

  // change gains, keeping the state (the integral is re-clamped to the new limit)
  void SetGains(const PidGains& gains);
  const PidGains& gains() const { return gains_; }

  // forget the integral and the derivative history (the next Update starts fresh)
  void Reset();

  // one step: set-point r and its rate r_dot, measurement y, time since the last step dt_s (> 0)
  Eigen::Vector3d Update(const Eigen::Vector3d& r, const Eigen::Vector3d& r_dot, const Eigen::Vector3d& y,
                         double dt_s);

  const Eigen::Vector3d& integral_term_N() const { return integral_term_N_; }
  const Eigen::Vector3d& filtered_velocity_m_per_s() const { return y_dot_filtered_; }

 private:
  // clang-format off
  PidGains gains_;
  Eigen::Vector3d integral_term_N_ = Eigen::Vector3d::Zero();  // Ki * integral of e, clamped
  Eigen::Vector3d y_previous_ = Eigen::Vector3d::Zero();       // last measurement, m
  Eigen::Vector3d y_dot_filtered_ = Eigen::Vector3d::Zero();   // low-passed measured velocity, m/s
  bool has_previous_ = false;                                  // false until the first Update
  // clang-format on
};

}  // namespace hst::core
