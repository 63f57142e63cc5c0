// The one interface every haptic backend implements: simulated Falcon, real Falcon over USB,
// replay of a recording.
//
// Frame and units (CHAI3D convention, SI): positions in metres in the device frame D whose origin
// is the workspace centre, x toward the user, y to the user's right, z up; velocities m/s;
// forces N applied by the device on the grip (and so on the hand).
//
// Threading: Open/Close from the application thread; BeginTick/Read/WriteForce and
// ApplyOperatorCommand from the servo thread only, once per tick, and they must not allocate,
// lock or log (the servo loop calls them at 1 kHz).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "devices/operator_command.h"

namespace hst::dev {

// clang-format off
struct DeviceSpec {
  std::string name;                          // e.g. "Novint Falcon (simulated)"
  Eigen::Vector3d workspace_min_D_m;         // workspace box, device frame, metres
  Eigen::Vector3d workspace_max_D_m;
  double max_force_N = 8.0;                  // hardware force ceiling (CHAI3D: 8 N for the Falcon)
  double max_stiffness_N_per_m = 3000.0;     // stability limit for virtual springs (CHAI3D)
  double max_damping_Ns_per_m = 20.0;        // stability limit for virtual dampers (CHAI3D)
  double nominal_rate_Hz = 1000.0;           // rate the backend is meant to be serviced at
};

enum class DeviceHealth {
  kClosed,                                   // not opened yet, or closed
  kOk,                                       // reading and accepting forces
  kHoming,                                   // open, but position is not trustworthy yet: no forces
  kFault,                                    // unusable until reopened; fault_reason says why
};

struct DeviceState {
  double t_s = 0.0;                          // sample time, seconds on the device's clock
  Eigen::Vector3d p_D_m = Eigen::Vector3d::Zero();     // grip position, device frame, m
  Eigen::Vector3d v_D_m_per_s = Eigen::Vector3d::Zero(); // grip velocity, device frame, m/s
  std::uint32_t buttons = 0;                 // grip buttons, bit i = button i pressed
  DeviceHealth health = DeviceHealth::kClosed;
  const char* fault_reason = "";             // static string, set when health == kFault
};
// clang-format on

class HapticDevice {
 public:
  virtual ~HapticDevice() = default;

  // connect; on failure returns false and fills *error with a sentence for the user
  virtual bool Open(std::string* error) = 0;
  // send zero force and disconnect; safe to call twice
  virtual void Close() = 0;

  virtual DeviceSpec Spec() const = 0;

  // called by the servo loop at the start of every tick, before Read, with the loop's time in
  // seconds since it started (virtual or real): a simulated device advances its physics to it;
  // a real device has its own clock and ignores it
  virtual void BeginTick(double /*now_s*/) {}
  // sample the device; false when no fresh sample could be read: *state then keeps the last
  // sample and state->health says whether the device is lost
  virtual bool Read(DeviceState* state) = 0;
  // command the force on the grip, device frame, N; the servo loop has already made it safe;
  // the force holds until the next WriteForce
  virtual void WriteForce(const Eigen::Vector3d& f_D_N) = 0;

  // a command for the simulated person holding the grip (simulated devices only)
  virtual void ApplyOperatorCommand(const OperatorCommand& /*command*/) {}
};

}  // namespace hst::dev
