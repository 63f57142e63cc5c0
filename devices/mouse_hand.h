// The hand the UI moves with the mouse (teacher demonstrates without a Falcon): the hand point
// glides toward the latest target (first-order, time constant smoothing_s, speed-limited), so a
// jumpy mouse becomes a plausible hand movement, and drags the grip through a firm spring.
#pragma once

#include "devices/hand.h"

namespace hst::dev {

// clang-format off
struct MouseHandOptions {
  double stiffness_N_per_m = 400.0;      // hand-grip spring
  double damping_Ns_per_m = 6.0;         // hand-grip damper
  double smoothing_s = 0.06;             // time constant of the glide toward the target
  double max_speed_m_per_s = 0.6;        // a hand does not teleport
};
// clang-format on

class MouseHand : public Hand {
 public:
  explicit MouseHand(const MouseHandOptions& options = {});
  const char* kind() const override { return "mouse"; }
  void Reset(const Eigen::Vector3d& p_D_m) override;
  HandCoupling Update(const GripSense& grip, double dt_s) override;
  // kSetTarget moves the target; buttons are not simulated for the mouse
  void Apply(const OperatorCommand& command) override;

  const Eigen::Vector3d& target_D_m() const { return target_D_m_; }

 private:
  MouseHandOptions options_;
  Eigen::Vector3d target_D_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d x_D_m_ = Eigen::Vector3d::Zero();
};

}  // namespace hst::dev
