// The last stage before a force reaches the motors: every force the servo loop writes passes
// through SafetyFilter::Apply, which alone decides whether force may flow at all.
//
// Guarantees (each tested in tests/devices/safety_filter_test.cpp):
//   - the output's vector norm never exceeds min(device limit, user cap) (default cap 4 N),
//     direction kept (HAPI's force_limit);
//   - after every start and resume (Arm) the limit ramps linearly from 0 to full over ramp_s
//     (default 0.5 s), and during the ramp the force itself changes by at most limit * dt / ramp_s
//     per tick, so nothing jumps at the hand when forces come on, not even a request that appears
//     in the middle of the ramp; a lag left at the ramp's end is released with a rate limit that
//     doubles every 20 ms (caught up within about 0.1 s);
//   - the tick that sees a fault outputs exactly zero, and the fault latches until ClearFault:
//     a missed deadline (tick later than max_lateness_s, default 5 ms), an exception in a force
//     effect, a non-finite force or device state, a device error or unplug, a device that stops
//     answering, a stale streamed set-point (watchdog), a grip faster than the velocity limit, a
//     guidance path leaving the workspace (tripped by the servo loop), or an emergency force-off. The status names the fault (enum) and why (static string);
//   - no force while the device is homing, and a fresh ramp once it is ready.
// Allocation-free and lock-free; used only on the servo thread.
#pragma once

#include <Eigen/Core>

#include "devices/haptic_device.h"

namespace hst::dev {

enum class ServoFault {
  kNone,
  kEmergencyStop,        // the user (or the app) asked for an emergency force-off
  kMissedDeadline,       // a tick ran later than max_lateness_s
  kEffectException,      // a force effect threw
  kNonFiniteForce,       // a force effect produced NaN or infinity
  kNonFiniteState,       // the device reported a NaN or infinite position or velocity
  kDeviceFault,          // the device reports an error (unplugged, USB error, ...)
  kDeviceNotResponding,  // too many consecutive reads without a fresh sample
  kStaleSetpoint,        // a streamed set-point was not refreshed within setpoint_timeout_s
  kVelocityLimit,        // the grip moved faster than velocity_limit_m_per_s
  kReferenceOutsideWorkspace,  // the guidance path leaves the device's workspace (servo loop)
};
const char* ServoFaultName(ServoFault fault);  // "none", "emergency-stop", ...

// clang-format off
struct SafetyLimits {
  double device_max_force_N = 8.0;       // the device's ceiling (DeviceSpec::max_force_N)
  double user_cap_N = 4.0;               // lower cap chosen by the user; min with the device's
  double ramp_s = 0.5;                   // ramp-in after every start and resume
  double max_lateness_s = 0.005;         // a tick later than this is a missed deadline
  int max_missed_reads = 10;             // consecutive reads without a fresh sample before a fault
  double setpoint_timeout_s = 0.1;       // a streamed set-point older than this is stale
  double velocity_limit_m_per_s = 2.0;   // grip speed that trips the velocity fault
};

// what the servo loop knows about this tick, for the filter to judge
struct SafetyInput {
  double t_s = 0.0;                      // loop time of this tick, s
  Eigen::Vector3d f_D_N = Eigen::Vector3d::Zero();  // requested force: the sum of the effects, N
  double lateness_s = 0.0;               // how late this tick started against its deadline, s
  const DeviceState* device = nullptr;   // the sample the effects used (required)
  bool sample_fresh = true;              // the last Read returned a new sample
  bool effect_threw = false;             // an effect threw while computing f_D_N
  double setpoint_age_s = -1.0;          // age of the streamed set-point, s; < 0 when none is in use
};

struct SafetyStatus {
  bool armed = false;                    // forces are enabled (between Arm and Disarm)
  ServoFault fault = ServoFault::kNone;  // latched fault, kNone when clear
  const char* reason = "";               // static text saying why (for the UI banner)
  double ramp_gain = 0.0;                // 0..1: fraction of the limit currently allowed
  double limit_N = 0.0;                  // the norm limit this tick (ramp x min(device, cap))
  bool clamped = false;                  // the request was larger than the limit this tick
  bool ramping = false;                  // forces are still coming on after a start or resume:
                                         // the output's change per tick is limited
  int missed_reads = 0;                  // consecutive reads without a fresh sample
};
// clang-format on

class SafetyFilter {
 public:
  explicit SafetyFilter(const SafetyLimits& limits = {});

  const SafetyLimits& limits() const { return limits_; }
  // the user cap, clamped to [0, device limit]
  void SetUserCap(double cap_N);
  // min(device limit, user cap): the most force the filter ever lets through
  double force_limit_N() const;

  // start or resume forces at t_s: the ramp restarts from zero (no effect while a fault latches)
  void Arm(double t_s);
  // stop forces without a fault (the user disabled them)
  void Disarm();
  // latch a fault; force is zero from this tick until ClearFault (and Arm) — reason must be static
  void Trip(ServoFault fault, const char* reason);
  // forget the latched fault; forces stay off until the next Arm
  void ClearFault();

  // judge one tick and return the force that may be written (zero unless everything is fine)
  Eigen::Vector3d Apply(const SafetyInput& input);

  const SafetyStatus& status() const { return status_; }
  bool faulted() const { return status_.fault != ServoFault::kNone; }
  // armed, no fault and the device ready: the effects are worth computing this tick
  bool ForcesAllowed() const { return status_.armed && !faulted() && !homing_; }

 private:
  // clang-format off
  SafetyLimits limits_;
  SafetyStatus status_;
  double ramp_start_s_ = 0.0;            // when the current ramp began
  bool homing_ = false;                  // the device was homing at the last Apply
  Eigen::Vector3d last_output_ = Eigen::Vector3d::Zero();  // the force the last Apply let through, N
  double last_t_s_ = 0.0;                // time of the last Apply, s

  // the output of an armed, healthy tick: clamped to the limit, slew-limited while ramping
  Eigen::Vector3d Limit(const Eigen::Vector3d& request, double t_s);
  // clang-format on
};

}  // namespace hst::dev
