// Force effects the servo loop sums each tick before the safety filter: the guidance controller
// (core/guidance.h) plus these device-side effects, and any effect the application adds.
//
// An effect is called on the servo thread once per tick and must not allocate, lock or log. An
// effect that throws is not fatal to the program: the loop catches it, faults and zeroes the force.
#pragma once

#include <Eigen/Core>

#include "devices/haptic_device.h"

namespace hst::dev {

// one source of force on the grip
class ForceEffect {
 public:
  virtual ~ForceEffect() = default;
  // force on the grip (device frame, N) at loop time t_s, given this tick's device sample
  virtual Eigen::Vector3d Force(double t_s, const DeviceState& state) = 0;
};

// clang-format off
struct WorkspaceWallOptions {
  double margin_m = 0.006;               // walls stand this far inside the workspace box
  double stiffness_N_per_m = 1500.0;     // per metre of penetration (<= the device's stability limit)
  double damping_Ns_per_m = 5.0;         // against outward motion while penetrating
};
// clang-format on

// soft virtual walls a margin inside the device's workspace box (a forbidden-region fixture):
// the grip is pushed back before it reaches the mechanical end stops
class WorkspaceWalls : public ForceEffect {
 public:
  WorkspaceWalls(const DeviceSpec& spec, const WorkspaceWallOptions& options = {});
  Eigen::Vector3d Force(double t_s, const DeviceState& state) override;

 private:
  Eigen::Vector3d min_D_m_, max_D_m_;
  WorkspaceWallOptions options_;
};

// a spring toward a set-point streamed by the application (hold the grip here); the loop's
// watchdog faults when the set-point is not refreshed in time
// clang-format off
struct SetpointSpring {
  Eigen::Vector3d p_D_m = Eigen::Vector3d::Zero();  // set-point, m
  double stiffness_N_per_m = 500.0;
  double damping_Ns_per_m = 5.0;
  Eigen::Vector3d Force(const DeviceState& state) const {
    return stiffness_N_per_m * (p_D_m - state.p_D_m) - damping_Ns_per_m * state.v_D_m_per_s;
  }
};
// clang-format on

}  // namespace hst::dev
