#include "core/guidance.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace hst::core {

namespace {

double Smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// minimum-jerk position fraction and its time derivative (per unit duration) at s in [0, 1]
void MinimumJerk(double s, double* fraction, double* rate) {
  s = std::clamp(s, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  *fraction = s3 * (10.0 - 15.0 * s + 6.0 * s2);
  *rate = s2 * (30.0 - 60.0 * s + 30.0 * s2);
}

}  // namespace

const char* GuidancePhaseName(GuidancePhase phase) {
  switch (phase) {
    case GuidancePhase::kIdle: return "idle";
    case GuidancePhase::kApproach: return "approach";
    case GuidancePhase::kSettle: return "settle";
    case GuidancePhase::kFollow: return "follow";
    case GuidancePhase::kRelease: return "release";
    case GuidancePhase::kDone: return "done";
  }
  return "unknown";
}

double FadingSchedule::GainForTrial(int trial) const {
  if (trials <= 1 || trial <= 0) return trial <= 0 ? first_gain : last_gain;
  const double s = std::min(1.0, static_cast<double>(trial) / (trials - 1));
  return first_gain + s * (last_gain - first_gain);
}

void GuidanceController::SetTrajectory(const ReferenceTrajectory* trajectory) {
  HST_ASSERT((trajectory == nullptr || !trajectory->empty()) && "guidance needs a non-empty trajectory");
  trajectory_ = trajectory;
  Abort();
}

bool GuidanceController::Start(const GuidanceOptions& options) {
  if (trajectory_ == nullptr) return false;
  HST_ASSERT(options.time_scale > 0 && options.gain >= 0 && "guidance time scale > 0 and gain >= 0");
  HST_ASSERT(options.approach_speed_m_per_s > 0 && options.release_s >= 0 && options.settle_s >= 0 &&
             "guidance approach speed > 0, settle and release >= 0");
  options_ = options;
  pid_.SetGains(options.gains);
  pid_.Reset();
  status_ = GuidanceStatus{};
  squared_error_sum_ = 0.0;
  started_ = true;
  status_.phase = GuidancePhase::kApproach;
  return true;
}

void GuidanceController::Stop() {
  if (!active() || status_.phase == GuidancePhase::kRelease) return;
  // the release starts on the next update, from the set-point of the last one
  hold_m_ = status_.p_ref_m;
  release_from_gain_ = status_.gain;
  status_.phase = GuidancePhase::kRelease;
  phase_start_s_ = -1.0;  // stamped by the next Update
}

void GuidanceController::Abort() {
  started_ = false;
  status_ = GuidanceStatus{};
  pid_.Reset();
}

bool GuidanceController::active() const {
  return status_.phase == GuidancePhase::kApproach || status_.phase == GuidancePhase::kSettle ||
         status_.phase == GuidancePhase::kFollow || status_.phase == GuidancePhase::kRelease;
}

void GuidanceController::Enter(GuidancePhase phase, double t_s) {
  status_.phase = phase;
  phase_start_s_ = t_s;
}

double GuidanceController::AssistGain(const ReferencePoint& ref, const Eigen::Vector3d& p_m, double* distance) const {
  const AssistAsNeeded& a = options_.assist;
  const Eigen::Matrix3d tube =
      ref.covariance_m2 + a.tube_floor_m * a.tube_floor_m * Eigen::Matrix3d::Identity();
  const Eigen::LLT<Eigen::Matrix3d> llt(tube);
  const Eigen::Vector3d whitened = llt.matrixL().solve(p_m - ref.p_m);
  const double d = whitened.norm();
  *distance = d;
  const double width = std::max(a.outside_sigma - a.inside_sigma, 1e-9);
  return a.min_gain + (1.0 - a.min_gain) * Smoothstep((d - a.inside_sigma) / width);
}

Eigen::Vector3d GuidanceController::Update(double t_s, double dt_s, const Eigen::Vector3d& p_m) {
  if (!active() || trajectory_ == nullptr) {
    status_.gain = 0.0;
    return Eigen::Vector3d::Zero();
  }
  const ReferenceTrajectory& ref = *trajectory_;
  if (started_) {
    started_ = false;
    approach_from_m_ = p_m;
    const double distance = (ref.StartPoint() - p_m).norm();
    approach_s_ = std::max(options_.approach_min_s, distance / options_.approach_speed_m_per_s);
    Enter(GuidancePhase::kApproach, t_s);
  }
  if (status_.phase == GuidancePhase::kRelease && phase_start_s_ < 0) phase_start_s_ = t_s;

  // advance the phase machine, then form the set-point of this tick
  if (status_.phase == GuidancePhase::kApproach && t_s - phase_start_s_ >= approach_s_) {
    Enter(GuidancePhase::kSettle, t_s);
  }
  if (status_.phase == GuidancePhase::kSettle && t_s - phase_start_s_ >= options_.settle_s) {
    Enter(GuidancePhase::kFollow, t_s);
  }
  const double follow_s = ref.duration_s() * options_.time_scale;
  if (status_.phase == GuidancePhase::kFollow && t_s - phase_start_s_ >= follow_s) {
    hold_m_ = ref.EndPoint();
    release_from_gain_ = status_.gain;
    status_.progress = 1.0;
    Enter(GuidancePhase::kRelease, t_s);
  }
  if (status_.phase == GuidancePhase::kRelease && t_s - phase_start_s_ >= options_.release_s) {
    Enter(GuidancePhase::kDone, t_s);
    status_.gain = 0.0;
    return Eigen::Vector3d::Zero();
  }

  Eigen::Vector3d r = Eigen::Vector3d::Zero(), r_dot = Eigen::Vector3d::Zero();
  double gain = options_.gain;
  status_.tube_distance = 0.0;
  switch (status_.phase) {
    case GuidancePhase::kApproach: {
      double fraction = 0, rate = 0;
      MinimumJerk((t_s - phase_start_s_) / approach_s_, &fraction, &rate);
      const Eigen::Vector3d delta = ref.StartPoint() - approach_from_m_;
      r = approach_from_m_ + fraction * delta;
      r_dot = (rate / approach_s_) * delta;
      break;
    }
    case GuidancePhase::kSettle: r = ref.StartPoint(); break;
    case GuidancePhase::kFollow: {
      const double elapsed = t_s - phase_start_s_;
      status_.reference_t_s = ref.start_s() + elapsed / options_.time_scale;
      status_.progress = std::clamp(elapsed / follow_s, 0.0, 1.0);
      const ReferencePoint point = ref.At(status_.reference_t_s);
      r = point.p_m;
      r_dot = point.v_m_per_s / options_.time_scale;
      if (options_.assist.enabled) gain *= AssistGain(point, p_m, &status_.tube_distance);
      break;
    }
    case GuidancePhase::kRelease: {
      r = hold_m_;
      const double fade = options_.release_s > 0 ? 1.0 - (t_s - phase_start_s_) / options_.release_s : 0.0;
      gain = release_from_gain_ * std::clamp(fade, 0.0, 1.0);
      break;
    }
    default: break;
  }

  const Eigen::Vector3d u = pid_.Update(r, r_dot, p_m, dt_s > 0 ? dt_s : 1e-3);
  status_.p_ref_m = r;
  status_.error_m = (r - p_m).norm();
  status_.gain = gain;
  if (status_.phase == GuidancePhase::kFollow) {
    squared_error_sum_ += status_.error_m * status_.error_m;
    ++status_.follow_ticks;
    status_.follow_rms_error_m = std::sqrt(squared_error_sum_ / static_cast<double>(status_.follow_ticks));
  }
  return gain * u;
}

}  // namespace hst::core
