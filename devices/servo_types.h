// What the UI and the servo loop exchange: commands in, snapshots out (both plain values copied
// through lock-free SPSC rings; see devices/servo_loop.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/guidance.h"
#include "core/reference_trajectory.h"
#include "devices/haptic_device.h"
#include "devices/loop_statistics.h"
#include "devices/operator_command.h"
#include "devices/safety_filter.h"

namespace hst::dev {

enum class ServoCommandType {
  kEnable,          // forces on (ramped in over ramp_s)
  kDisable,         // forces off, guidance aborted; not a fault
  kClearFault,      // forget a latched fault; forces come back (ramped) if enabled
  kEmergencyStop,   // force off now, latched as a fault until kClearFault
  kSetTrajectory,   // `trajectory` becomes the guidance path (the loop takes ownership)
  kStartGuidance,   // guide along the path with `guidance` options
  kStopGuidance,    // release the guidance (fades out)
  kSetSetpoint,     // hold the grip at p_D_m with stiffness `value` (N/m); refresh within the timeout
  kClearSetpoint,   // stop holding
  kOperator,        // pass `op` to the simulated operator (mouse hand target, perform, condition)
  kSetUserForceCap, // the user's force cap, `value` N (clamped to the device limit)
  kSetWalls,        // workspace walls on/off (`flag`)
  kSetDamping,      // viscous damping field, `value` N s/m (clamped to the device limit)
  kResetStatistics, // restart the loop statistics
};

// clang-format off
struct ServoCommand {
  ServoCommandType type = ServoCommandType::kEnable;
  core::GuidanceOptions guidance;                    // kStartGuidance
  const core::ReferenceTrajectory* trajectory = nullptr;  // kSetTrajectory: heap object, owned by the loop once sent
  Eigen::Vector3d p_D_m = Eigen::Vector3d::Zero();   // kSetSetpoint
  double value = 0.0;                                // kSetSetpoint, kSetUserForceCap, kSetDamping
  bool flag = false;                                 // kSetWalls
  OperatorCommand op;                                // kOperator

  static ServoCommand Of(ServoCommandType type) { ServoCommand c; c.type = type; return c; }
  static ServoCommand StartGuidance(const core::GuidanceOptions& options) {
    ServoCommand c; c.type = ServoCommandType::kStartGuidance; c.guidance = options; return c;
  }
  static ServoCommand Setpoint(const Eigen::Vector3d& p_D_m, double stiffness_N_per_m) {
    ServoCommand c; c.type = ServoCommandType::kSetSetpoint; c.p_D_m = p_D_m; c.value = stiffness_N_per_m; return c;
  }
  static ServoCommand Operator(const OperatorCommand& op) {
    ServoCommand c; c.type = ServoCommandType::kOperator; c.op = op; return c;
  }
  static ServoCommand HandTarget(const Eigen::Vector3d& p_D_m) {
    OperatorCommand op; op.type = OperatorCommandType::kSetTarget; op.p_D_m = p_D_m; return Operator(op);
  }
  static ServoCommand Value(ServoCommandType type, double value) {
    ServoCommand c; c.type = type; c.value = value; return c;
  }
};

// the loop's state after one tick
struct ServoSnapshot {
  std::uint64_t tick = 0;                            // tick number since the loop started
  double t_s = 0.0;                                  // loop time of the tick, s
  DeviceState device;                                // the sample the tick used
  bool sample_fresh = false;                         // the device delivered a new sample this tick
  Eigen::Vector3d f_request_D_N = Eigen::Vector3d::Zero();  // sum of the effects, before the filter, N
  Eigen::Vector3d f_cmd_D_N = Eigen::Vector3d::Zero();      // force written to the device, N
  bool enabled = false;                              // the user wants forces on
  SafetyStatus safety;                               // armed, fault + reason, ramp, limit, clamped
  core::GuidanceStatus guidance;                     // phase, set-point, tracking error
  bool guidance_gains_clamped = false;               // the requested gains exceeded the device limits
  bool setpoint_active = false;                      // a streamed set-point is held
  bool walls = true;                                 // workspace walls on
  bool recording = false;                            // an attached recorder is writing
  LoopStats stats;                                   // rate, period error, overruns
};
// clang-format on

}  // namespace hst::dev
