#include "devices/safety_filter.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace hst::dev {

const char* ServoFaultName(ServoFault fault) {
  switch (fault) {
    case ServoFault::kNone: return "none";
    case ServoFault::kEmergencyStop: return "emergency-stop";
    case ServoFault::kMissedDeadline: return "missed-deadline";
    case ServoFault::kEffectException: return "effect-exception";
    case ServoFault::kNonFiniteForce: return "non-finite-force";
    case ServoFault::kNonFiniteState: return "non-finite-state";
    case ServoFault::kDeviceFault: return "device-fault";
    case ServoFault::kDeviceNotResponding: return "device-not-responding";
    case ServoFault::kStaleSetpoint: return "stale-setpoint";
    case ServoFault::kVelocityLimit: return "velocity-limit";
    case ServoFault::kReferenceOutsideWorkspace: return "reference-outside-workspace";
  }
  return "unknown";
}

SafetyFilter::SafetyFilter(const SafetyLimits& limits) : limits_(limits) {
  HST_ASSERT(limits.device_max_force_N >= 0 && limits.ramp_s >= 0 && limits.max_lateness_s > 0 &&
             limits.max_missed_reads >= 0 && limits.setpoint_timeout_s > 0 && limits.velocity_limit_m_per_s > 0 &&
             "safety limits must be non-negative (timeouts positive)");
  SetUserCap(limits.user_cap_N);
}

void SafetyFilter::SetUserCap(double cap_N) {
  limits_.user_cap_N = std::isfinite(cap_N) ? std::clamp(cap_N, 0.0, limits_.device_max_force_N) : 0.0;
}

double SafetyFilter::force_limit_N() const { return std::min(limits_.device_max_force_N, limits_.user_cap_N); }

namespace {

// after the ramp, the force's allowed rate of change doubles this often until it has caught up
constexpr double kCatchUpDoubling_s = 0.02;

// v scaled down to norm `limit` when longer, direction kept
Eigen::Vector3d ClampNorm(const Eigen::Vector3d& v, double limit) {
  const double norm = v.norm();
  if (norm <= limit) return v;
  if (!(limit > 0)) return Eigen::Vector3d::Zero();
  Eigen::Vector3d f = v * (limit / norm);
  // rounding can leave the scaled norm an ulp above the limit; never let it
  while (f.norm() > limit) f *= 1.0 - 1e-15;
  return f;
}

}  // namespace

void SafetyFilter::Arm(double t_s) {
  status_.armed = true;
  status_.ramping = true;
  ramp_start_s_ = t_s;
}

void SafetyFilter::Disarm() { status_.armed = false; }

void SafetyFilter::Trip(ServoFault fault, const char* reason) {
  if (faulted() || fault == ServoFault::kNone) return;  // the first fault is the one that explains
  status_.fault = fault;
  status_.reason = reason != nullptr ? reason : "";
}

void SafetyFilter::ClearFault() {
  status_.fault = ServoFault::kNone;
  status_.reason = "";
  status_.armed = false;
  status_.missed_reads = 0;
}

Eigen::Vector3d SafetyFilter::Apply(const SafetyInput& input) {
  HST_ASSERT(input.device != nullptr && "SafetyInput needs the device sample");
  const DeviceState& device = *input.device;
  status_.clamped = false;
  status_.missed_reads = input.sample_fresh ? 0 : status_.missed_reads + 1;

  // judge the tick: the first problem found latches
  if (input.lateness_s > limits_.max_lateness_s) {
    Trip(ServoFault::kMissedDeadline, "a servo tick missed its deadline by more than the allowed lateness");
  } else if (input.effect_threw) {
    Trip(ServoFault::kEffectException, "a force effect threw an exception");
  } else if (device.health == DeviceHealth::kFault) {
    Trip(ServoFault::kDeviceFault, device.fault_reason[0] != '\0' ? device.fault_reason : "the device reported a fault");
  } else if (device.health == DeviceHealth::kClosed) {
    Trip(ServoFault::kDeviceFault, "the device is not open");
  } else if (!device.p_D_m.allFinite() || !device.v_D_m_per_s.allFinite()) {
    Trip(ServoFault::kNonFiniteState, "the device reported a position or velocity that is not a number");
  } else if (status_.missed_reads > limits_.max_missed_reads) {
    Trip(ServoFault::kDeviceNotResponding, "the device stopped delivering samples");
  } else if (!input.f_D_N.allFinite()) {
    Trip(ServoFault::kNonFiniteForce, "a force effect produced a force that is not a number");
  } else if (input.setpoint_age_s > limits_.setpoint_timeout_s) {
    Trip(ServoFault::kStaleSetpoint, "the streamed set-point was not refreshed in time");
  } else if (device.v_D_m_per_s.norm() > limits_.velocity_limit_m_per_s) {
    Trip(ServoFault::kVelocityLimit, "the grip moved faster than the velocity limit");
  }

  // no force before homing completes, and a fresh ramp once it has
  const bool homing = device.health == DeviceHealth::kHoming;
  if (homing_ && !homing) {
    ramp_start_s_ = input.t_s;
    status_.ramping = true;
  }
  homing_ = homing;

  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  if (status_.armed && !faulted() && !homing_) {
    f = Limit(input.f_D_N, input.t_s);
  } else {
    status_.ramp_gain = 0.0;
    status_.limit_N = 0.0;
  }
  last_output_ = f;
  last_t_s_ = input.t_s;
  return f;
}

Eigen::Vector3d SafetyFilter::Limit(const Eigen::Vector3d& request, double t_s) {
  status_.ramp_gain = limits_.ramp_s > 0 ? std::clamp((t_s - ramp_start_s_) / limits_.ramp_s, 0.0, 1.0) : 1.0;
  status_.limit_N = status_.ramp_gain * force_limit_N();

  // clamp by vector norm, keeping the direction
  status_.clamped = request.norm() > status_.limit_N;
  Eigen::Vector3d f = ClampNorm(request, status_.limit_N);
  if (!status_.ramping || !(limits_.ramp_s > 0)) {
    status_.ramping = false;
    return f;
  }
  // coming on: move from the last output toward the request by at most the ramp's slope (a
  // request that appears mid-ramp must not jump). After the ramp the allowed rate doubles every
  // kCatchUpDoubling_s, so a lag left at its end is released smoothly within ~0.1 s, never at once
  const double dt_s = std::max(0.0, t_s - std::max(last_t_s_, ramp_start_s_));
  const double after_ramp_s = std::max(0.0, t_s - ramp_start_s_ - limits_.ramp_s);
  const double max_step_N =
      force_limit_N() * dt_s / limits_.ramp_s * std::exp2(std::min(after_ramp_s / kCatchUpDoubling_s, 30.0));
  if (after_ramp_s > 0 && max_step_N >= 2.0 * force_limit_N()) {
    status_.ramping = false;  // any change is allowed now
    return f;
  }
  const Eigen::Vector3d previous = ClampNorm(last_output_, status_.limit_N);
  const Eigen::Vector3d change = f - previous;
  const double change_N = change.norm();
  if (change_N > max_step_N) {
    f = ClampNorm(previous + change * (max_step_N / change_N), status_.limit_N);
  } else if (status_.ramp_gain >= 1.0) {
    status_.ramping = false;
  }
  return f;
}

}  // namespace hst::dev
