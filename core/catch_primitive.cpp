#include "core/catch_primitive.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace hst::core {

CatchPrimitive::CatchPrimitive(const HandGeometry& hand, const SpinParams& params, double t0_s,
                               const HandJoints& q_start, const HandJoints& qdot_start)
    : params_(params.catching), touch_threshold_N_(params.touch_threshold_N), t0_s_(t0_s) {
  contact_s_[0] = contact_s_[1] = std::numeric_limits<double>::quiet_NaN();
  // the catch-ready angles: finger 1 on the left, finger 2 on the right, turned ccw
  const double off = params.expert.catch_offset_deg * M_PI / 180.0;
  const std::array<double, 2> theta{M_PI + off, off};
  std::array<double, 2> rho{};
  for (int f = 0; f < 2; ++f) rho[f] = hand.contact_radius_m() - params_.close_depth_m;
  HandJoints q_closed = q_start;
  const bool reachable = HandInverseKinematics(hand, rho, theta, &q_closed);
  HST_ASSERT(reachable && "the catch pose must be reachable from the catch-ready pose");
  // the shortest way round for each joint (IK returns angles in (-pi, pi])
  for (int j = 0; j < 4; ++j) {
    q_closed(j) += 2.0 * M_PI * std::round((q_start(j) - q_closed(j)) / (2.0 * M_PI));
    close_[j] = QuinticSegment(q_start(j), qdot_start(j), 0, q_closed(j), 0, 0, params_.close_time_s);
  }
}

HandReference CatchPrimitive::Step(const HandSensors& sensors) {
  HandReference ref;
  const double t = sensors.t_s - t0_s_;
  // a tip that never touches (a miss) freezes anyway, so the hand always ends holding still
  const double give_up_s = params_.close_time_s + 0.15;
  for (int f = 0; f < 2; ++f) {
    if (std::isnan(contact_s_[f]) && sensors.touch_N[f] > touch_threshold_N_) contact_s_[f] = sensors.t_s;
    const bool touched = !std::isnan(contact_s_[f]);
    if (!frozen_[f] && ((touched && sensors.t_s - contact_s_[f] >= params_.freeze_after_contact_s) ||
                        t >= give_up_s)) {
      frozen_[f] = true;
      q_frozen_.segment<2>(2 * f) = FingerJoints(sensors.q_rad, f);
    }
    for (int j = 2 * f; j < 2 * f + 2; ++j) {
      ref.q_rad(j) = frozen_[f] ? q_frozen_(j) : close_[j].Position(t);
      ref.qdot_rad_per_s(j) = frozen_[f] ? 0.0 : close_[j].Velocity(t);
    }
    if (touched) {
      const double ramp = std::clamp((sensors.t_s - contact_s_[f]) / params_.squeeze_ramp_s, 0.0, 1.0);
      ref.f_N(2 * f) = params_.squeeze_N * ramp;
    }
    ref.kd_scale[f] = frozen_[f] ? params_.hold_kd_scale : 1.0;
  }
  return ref;
}

}  // namespace hst::core
