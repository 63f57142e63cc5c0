#include "devices/expert_hand.h"

#include <algorithm>
#include <utility>

#include "core/error.h"

namespace hst::dev {

namespace {

double MinimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

}  // namespace

ExpertHand::ExpertHand(std::vector<core::ReferenceTrajectory> performances, const ExpertHandOptions& options)
    : performances_(std::move(performances)), options_(options) {
  HST_ASSERT(!performances_.empty() && "the scripted expert needs at least one performance");
  for (const auto& p : performances_) HST_ASSERT(!p.empty() && "empty performance");
}

void ExpertHand::Reset(const Eigen::Vector3d& p_D_m) {
  x_D_m_ = p_D_m;
  phase_ = Phase::kIdle;
  t_s_ = 0.0;
}

void ExpertHand::Apply(const OperatorCommand& command) {
  if (command.type != OperatorCommandType::kPerform || busy()) return;
  const int n = performances();
  current_ = &performances_[static_cast<std::size_t>(((command.index % n) + n) % n)];
  from_D_m_ = x_D_m_;
  approach_s_ = std::max(options_.approach_min_s,
                         (current_->StartPoint() - x_D_m_).norm() / options_.approach_speed_m_per_s);
  phase_ = Phase::kApproach;
  phase_start_s_ = t_s_;
}

HandCoupling ExpertHand::Update(const GripSense& /*grip*/, double dt_s) {
  const Eigen::Vector3d x_before = x_D_m_;
  t_s_ += dt_s;
  const double in_phase = t_s_ - phase_start_s_;
  std::uint32_t buttons = 0;
  switch (phase_) {
    case Phase::kIdle: break;
    case Phase::kApproach:
      x_D_m_ = from_D_m_ + MinimumJerk(in_phase / approach_s_) * (current_->StartPoint() - from_D_m_);
      if (in_phase >= approach_s_) {
        phase_ = Phase::kPause;
        phase_start_s_ = t_s_;
      }
      break;
    case Phase::kPause:
      x_D_m_ = current_->StartPoint();
      if (in_phase >= options_.pause_s - options_.press_lead_s) buttons = options_.record_button;
      if (in_phase >= options_.pause_s) {
        phase_ = Phase::kPerform;
        phase_start_s_ = t_s_;
      }
      break;
    case Phase::kPerform:
      buttons = options_.record_button;
      x_D_m_ = current_->At(current_->start_s() + in_phase).p_m;
      if (in_phase >= current_->duration_s()) {
        phase_ = Phase::kRelease;
        phase_start_s_ = t_s_;
      }
      break;
    case Phase::kRelease:
      x_D_m_ = current_->EndPoint();
      if (in_phase < options_.release_lag_s) {
        buttons = options_.record_button;
      } else {
        phase_ = Phase::kIdle;
        ++completed_;
      }
      break;
  }
  // the coupling describes the tick about to be integrated: from the previous point to this one
  HandCoupling c;
  c.x_D_m = x_before;
  c.v_D_m_per_s = (x_D_m_ - x_before) / dt_s;
  c.stiffness_N_per_m = options_.stiffness_N_per_m;
  c.damping_Ns_per_m = options_.damping_Ns_per_m;
  c.buttons = buttons;
  return c;
}

}  // namespace hst::dev
