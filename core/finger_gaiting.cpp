#include "core/finger_gaiting.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace hst::core {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kHomeTheta[2] = {M_PI, 0.0};

std::array<double, 2> StartAngles(const SpinParams& params) {
  const double half = 0.5 * params.gaiting.max_roll_deg * kDegToRad;
  return {kHomeTheta[0] + half, kHomeTheta[1] + half};
}

}  // namespace

HandJoints FingerGaitingTask::StartPose(const HandGeometry& hand, const SpinParams& params) {
  HandJoints q;
  const double rho = hand.contact_radius_m() + params.expert.open_clearance_m;
  const bool ok = HandInverseKinematics(hand, {rho, rho}, StartAngles(params), &q);
  HST_ASSERT(ok && "the gaiting start pose must be reachable");
  return q;
}

FingerGaitingTask::FingerGaitingTask(const HandGeometry& hand, const SpinParams& params,
                                     double target_rad)
    : hand_(hand), params_(params), target_rad_(target_rad) {
  theta_start_ = StartAngles(params);
  last_.q_rad = StartPose(hand, params);
  first_touch_s_[0] = first_touch_s_[1] = std::numeric_limits<double>::quiet_NaN();
}

HandJoints FingerGaitingTask::PoseAt(double rho_m, const std::array<double, 2>& theta) const {
  HandJoints q;
  const bool ok = HandInverseKinematics(hand_, {rho_m, rho_m}, theta, &q);
  HST_ASSERT(ok && "a gaiting pose must be reachable");
  // keep joints continuous with the previous reference
  for (int j = 0; j < 4; ++j) q(j) += 2.0 * M_PI * std::round((last_.q_rad(j) - q(j)) / (2.0 * M_PI));
  return q;
}

void FingerGaitingTask::Enter(Stage stage, double t_s) {
  stage_ = stage;
  stage_start_s_ = t_s;
}

HandPhase FingerGaitingTask::phase() const {
  switch (stage_) {
    case Stage::kWaitFrame: return rounds_ == 0 ? HandPhase::kOpen : HandPhase::kRegrasp;
    case Stage::kGrasp:
    case Stage::kSqueeze: return HandPhase::kGrasp;
    case Stage::kRoll: return HandPhase::kRoll;
    case Stage::kRelease: return HandPhase::kRelease;
    case Stage::kReturn: return HandPhase::kRegrasp;
    case Stage::kDone: return HandPhase::kHold;
  }
  return HandPhase::kOpen;
}

HandReference FingerGaitingTask::Step(const HandSensors& sensors, const VisionFrame* frame) {
  const double t = sensors.t_s;
  const GaitingParams& g = params_.gaiting;
  const double rho_open = hand_.contact_radius_m() + params_.expert.open_clearance_m;
  const double rho_grasp = hand_.contact_radius_m() - params_.expert.grasp_depth_m;
  if (frame && frame->detected && frame->capture_time_s >= wait_after_s_) measured_rad_ = frame->angle_rad;
  const double u = [&] {
    const double d = stage_ == Stage::kGrasp     ? g.grasp_time_s
                     : stage_ == Stage::kSqueeze ? g.squeeze_time_s
                     : stage_ == Stage::kRoll    ? roll_time_s_
                     : stage_ == Stage::kRelease ? g.release_time_s
                     : stage_ == Stage::kReturn  ? g.return_time_s
                                                 : 1.0;
    return (t - stage_start_s_) / d;
  }();

  HandReference ref = last_;
  ref.qdot_rad_per_s.setZero();
  ref.f_N.setZero();
  switch (stage_) {
    case Stage::kWaitFrame: {
      // plan the next round from a frame taken with the disk at rest
      if (!measured_rad_) break;
      const double remaining = target_rad_ - *measured_rad_;
      if (remaining < g.tolerance_deg * kDegToRad) {
        Enter(Stage::kDone, t);
        break;
      }
      roll_rad_ = std::min(remaining, g.max_roll_deg * kDegToRad);
      roll_time_s_ = g.roll_base_s + g.roll_per_deg_s * roll_rad_ / kDegToRad;
      ++rounds_;
      first_touch_s_[0] = first_touch_s_[1] = std::numeric_limits<double>::quiet_NaN();
      Enter(Stage::kGrasp, t);
      break;
    }
    case Stage::kGrasp: {
      ref.q_rad = PoseAt(rho_open + (rho_grasp - rho_open) * MinJerk(u), theta_start_);
      if (u >= 1.0) Enter(Stage::kSqueeze, t);
      break;
    }
    case Stage::kSqueeze:
    case Stage::kRoll: {
      // normal force only after each tip feels the disk
      double gate[2];
      for (int f = 0; f < 2; ++f) {
        if (std::isnan(first_touch_s_[f]) && sensors.touch_N[f] > params_.touch_threshold_N) first_touch_s_[f] = t;
        gate[f] = std::isnan(first_touch_s_[f]) ? 0.0 : std::clamp((t - first_touch_s_[f]) / g.squeeze_time_s, 0.0, 1.0);
      }
      if (stage_ == Stage::kSqueeze) {
        ref.q_rad = PoseAt(rho_grasp, theta_start_);
        if (u >= 1.0) {
          if (rounds_ == 1) first_squeeze_end_s_ = t;
          Enter(Stage::kRoll, t);
        }
      } else {
        // roll the disk clockwise by roll_rad_ along the no-slip relation, with the inertial
        // feed-forward of the minimum-jerk disk motion
        const double phi = roll_rad_ * MinJerk(u);
        const double phi_acc = roll_rad_ * MinJerkAccel(u) / (roll_time_s_ * roll_time_s_);
        std::array<double, 2> theta{};
        for (int f = 0; f < 2; ++f) theta[f] = RollingContact(hand_, f, theta_start_[f], 0.0).TipAngleFor(phi);
        ref.q_rad = PoseAt(rho_grasp, theta);
        const double ft = hand_.disk_inertia_kg_m2 * phi_acc / (2.0 * hand_.disk_radius_m);
        for (int f = 0; f < 2; ++f) ref.f_N(2 * f + 1) = ft * gate[f];
        if (u >= 1.0) {
          theta_end_ = theta;
          const bool last_round = roll_rad_ < g.max_roll_deg * kDegToRad - 1e-9;
          Enter(last_round ? Stage::kDone : Stage::kRelease, t);
        }
      }
      for (int f = 0; f < 2; ++f) ref.f_N(2 * f) = g.squeeze_N * gate[f];
      // keep the rolled joints' rate consistent for the PD
      if (stage_ == Stage::kRoll && t > last_t_s_) ref.qdot_rad_per_s = (ref.q_rad - last_.q_rad) / (t - last_t_s_);
      break;
    }
    case Stage::kRelease: {
      ref.q_rad = PoseAt(rho_grasp + (rho_open - rho_grasp) * MinJerk(u), theta_end_);
      if (u >= 1.0) {
        for (int j = 0; j < 4; ++j)
          back_[j] = QuinticSegment(ref.q_rad(j), 0, 0, StartPose(hand_, params_)(j), 0, 0, g.return_time_s);
        Enter(Stage::kReturn, t);
      }
      break;
    }
    case Stage::kReturn: {
      for (int j = 0; j < 4; ++j) {
        ref.q_rad(j) = back_[j].Position(t - stage_start_s_);
        ref.qdot_rad_per_s(j) = back_[j].Velocity(t - stage_start_s_);
      }
      if (u >= 1.0) {
        // the disk has been still since the roll ended; a frame taken from now on is good
        wait_after_s_ = t;
        measured_rad_.reset();
        Enter(Stage::kWaitFrame, t);
      }
      break;
    }
    case Stage::kDone: {
      // hold the disk where the last roll left it (or stay open if no roll was needed)
      if (rounds_ > 0) {
        for (int f = 0; f < 2; ++f) ref.f_N(2 * f) = g.squeeze_N;
      }
      break;
    }
  }
  last_ = ref;
  last_t_s_ = t;
  return ref;
}

}  // namespace hst::core
