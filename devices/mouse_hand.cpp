#include "devices/mouse_hand.h"

#include <cmath>

namespace hst::dev {

MouseHand::MouseHand(const MouseHandOptions& options) : options_(options) {}

void MouseHand::Reset(const Eigen::Vector3d& p_D_m) {
  target_D_m_ = p_D_m;
  x_D_m_ = p_D_m;
}

void MouseHand::Apply(const OperatorCommand& command) {
  if (command.type == OperatorCommandType::kSetTarget && command.p_D_m.allFinite()) target_D_m_ = command.p_D_m;
}

HandCoupling MouseHand::Update(const GripSense& /*grip*/, double dt_s) {
  // glide toward the target: first-order lag, then a speed limit
  const double alpha = 1.0 - std::exp(-dt_s / options_.smoothing_s);
  Eigen::Vector3d v = alpha * (target_D_m_ - x_D_m_) / dt_s;
  const double speed = v.norm();
  if (speed > options_.max_speed_m_per_s) v *= options_.max_speed_m_per_s / speed;
  HandCoupling c;
  c.x_D_m = x_D_m_;
  c.v_D_m_per_s = v;
  x_D_m_ += v * dt_s;
  c.stiffness_N_per_m = options_.stiffness_N_per_m;
  c.damping_Ns_per_m = options_.damping_Ns_per_m;
  return c;
}

}  // namespace hst::dev
