#include "core/spin_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace hst::core {

const char* HandPhaseName(HandPhase phase) {
  switch (phase) {
    case HandPhase::kOpen: return "open";
    case HandPhase::kGrasp: return "grasp";
    case HandPhase::kWindUp: return "wind-up";
    case HandPhase::kSpin: return "spin";
    case HandPhase::kRelease: return "release";
    case HandPhase::kFreeRotation: return "free rotation";
    case HandPhase::kCatch: return "catch";
    case HandPhase::kHold: return "hold";
    case HandPhase::kRoll: return "roll";
    case HandPhase::kRegrasp: return "regrasp";
  }
  return "?";
}

HandJoints ControlTorques(const HandGeometry& hand, const ControlGains& gains,
                          const HandSensors& sensors, const HandReference& ref) {
  HandJoints tau;
  for (int f = 0; f < 2; ++f) {
    const Eigen::Vector2d q = FingerJoints(sensors.q_rad, f);
    const PlanarFinger& finger = hand.fingers[f];
    // feed-forward: the wanted tip force, turned into world axes at the measured tip
    const ContactFrame frame = ContactFrameAt(hand, FingertipPosition(finger, q));
    const Eigen::Vector2d f_W = ContactToWorld(frame, ref.f_N(2 * f), ref.f_N(2 * f + 1));
    const Eigen::Vector2d tau_ff = FingerJacobian(finger, q).transpose() * f_W;
    // feedback: joint PD
    const Eigen::Vector2d e = ref.q_rad.segment<2>(2 * f) - q;
    const Eigen::Vector2d edot = ref.qdot_rad_per_s.segment<2>(2 * f) - sensors.qdot_rad_per_s.segment<2>(2 * f);
    const Eigen::Vector2d tau_fb =
        gains.kp_Nm_per_rad * e + gains.kd_Nm_s_per_rad * ref.kd_scale[f] * edot;
    tau.segment<2>(2 * f) = tau_ff + tau_fb;
  }
  // the motors saturate; the simulator would clip too, but the controller must know its limit
  return tau.cwiseMax(-gains.torque_limit_Nm).cwiseMin(gains.torque_limit_Nm);
}

SpinTask::SpinTask(const HandGeometry& hand, const SpinParams& params, ReferenceProfile motion,
                   bool gate_squeeze_on_touch, std::optional<CatchPlan> catch_plan)
    : hand_(hand),
      params_(params),
      motion_(std::move(motion)),
      gate_squeeze_(gate_squeeze_on_touch),
      catch_plan_(catch_plan) {
  first_touch_s_[0] = first_touch_s_[1] = std::numeric_limits<double>::quiet_NaN();
  fire_time_s_ = std::numeric_limits<double>::quiet_NaN();
  if (catch_plan_) {
    CatchTriggerConfig config;
    config.target_rad = catch_plan_->target_rad;
    config.vision_delay_s = params.catching.vision_delay_s;
    config.catch_delay_s = catch_plan_->catch_delay_s;
    config.fit_frames = params.catching.fit_frames;
    config.nominal_speed_rad_per_s = params.catching.nominal_speed_deg_per_s * M_PI / 180.0;
    // frames from the release on see the disk coasting; earlier ones see it in the fingers
    config.fit_start_s = motion_.timeline.release_start_s;
    trigger_.emplace(config);
  }
}

HandPhase SpinTask::MotionPhase(double t_s) const {
  const SpinTimeline& tl = motion_.timeline;
  if (t_s < tl.grasp_start_s) return HandPhase::kOpen;
  if (t_s < tl.windup_start_s) return HandPhase::kGrasp;
  if (t_s < tl.spin_start_s) return HandPhase::kWindUp;
  if (t_s < tl.release_start_s) return HandPhase::kSpin;
  if (t_s < tl.return_start_s) return HandPhase::kRelease;
  return HandPhase::kFreeRotation;
}

HandReference SpinTask::Step(const HandSensors& sensors, const VisionFrame* frame) {
  const double t = sensors.t_s;
  if (trigger_ && frame) trigger_->AddFrame(*frame);
  if (catch_) {
    HandReference ref = catch_->Step(sensors);
    phase_ = catch_->holding() ? HandPhase::kHold : HandPhase::kCatch;
    return ref;
  }

  HandReference ref = motion_.At(t);
  if (gate_squeeze_) {
    // the teacher pushes only once a tip feels the disk, ramping in over squeeze_gate_s
    for (int f = 0; f < 2; ++f) {
      if (std::isnan(first_touch_s_[f]) && sensors.touch_N[f] > params_.touch_threshold_N)
        first_touch_s_[f] = t;
      const double gate = std::isnan(first_touch_s_[f])
                              ? 0.0
                              : std::clamp((t - first_touch_s_[f]) / params_.expert.squeeze_gate_s, 0.0, 1.0);
      ref.f_N.segment<2>(2 * f) *= gate;
    }
  }
  phase_ = MotionPhase(t);

  // eq. 5.1, armed once the tips are clear of the disk; the catch starts from the returning
  // fingers' own motion (a catch from rest towards a stale pose demanded 7-16 N m and missed)
  if (trigger_ && t >= arm_time_s() && trigger_->ShouldFire(t)) {
    fire_time_s_ = t;
    catch_.emplace(hand_, params_, t, ref.q_rad, ref.qdot_rad_per_s);
    ref = catch_->Step(sensors);
    phase_ = HandPhase::kCatch;
  }
  return ref;
}

}  // namespace hst::core
