#include "core/catch_delay_ilc.h"

#include <cmath>

#include "core/error.h"

namespace hst::core {

CatchDelayIlc::CatchDelayIlc(double gain_s_per_deg, double initial_delay_s, double target_deg)
    : gain_s_per_deg_(gain_s_per_deg), delay_s_(initial_delay_s), target_deg_(target_deg) {
  HST_ASSERT(gain_s_per_deg > 0.0 && "the learning gain must be positive (see the sign note)");
}

double CatchDelayIlc::Update(double final_deg) {
  IlcIteration it;
  it.iteration = static_cast<int>(history_.size());
  it.delay_s = delay_s_;
  it.final_deg = final_deg;
  it.error_deg = final_deg - target_deg_;
  history_.push_back(it);
  // the convergent sign: overshoot -> longer assumed delay -> earlier trigger
  delay_s_ += gain_s_per_deg_ * it.error_deg;
  return delay_s_;
}

bool CatchDelayIlc::Converged(double tol_deg, int window) const {
  if (window <= 0 || static_cast<int>(history_.size()) < window) return false;
  for (size_t i = history_.size() - window; i < history_.size(); ++i)
    if (std::abs(history_[i].error_deg) > tol_deg) return false;
  return true;
}

}  // namespace hst::core
