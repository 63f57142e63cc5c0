#include "core/catch_trigger.h"

#include "core/error.h"

namespace hst::core {

CatchTrigger::CatchTrigger(const CatchTriggerConfig& config) : config_(config) {
  HST_ASSERT(config.fit_frames >= 1 && "the line fit needs at least one frame");
}

void CatchTrigger::AddFrame(const VisionFrame& frame) {
  if (!frame.detected || frame.capture_time_s < config_.fit_start_s) return;
  frames_.push_back(frame);
  if (static_cast<int>(frames_.size()) > config_.fit_frames) frames_.erase(frames_.begin());
  Fit();
}

void CatchTrigger::Fit() {
  const int n = static_cast<int>(frames_.size());
  // centre the times on the newest frame so the intercept is that frame's fitted angle
  t_ref_s_ = frames_.back().delivery_time_s;
  if (n == 1) {
    intercept_rad_ = frames_.back().angle_rad;
    slope_rad_per_s_ = config_.nominal_speed_rad_per_s;
    return;
  }
  double st = 0, sa = 0, stt = 0, sta = 0;
  for (const VisionFrame& f : frames_) {
    const double t = f.delivery_time_s - t_ref_s_;
    st += t;
    sa += f.angle_rad;
    stt += t * t;
    sta += t * f.angle_rad;
  }
  const double denom = n * stt - st * st;
  slope_rad_per_s_ = denom > 0.0 ? (n * sta - st * sa) / denom : config_.nominal_speed_rad_per_s;
  intercept_rad_ = (sa - slope_rad_per_s_ * st) / n;
}

double CatchTrigger::SpeedEstimate() const {
  return frames_.empty() ? config_.nominal_speed_rad_per_s : slope_rad_per_s_;
}

std::optional<double> CatchTrigger::MeasuredAngleAt(double t_s) const {
  if (frames_.empty()) return std::nullopt;
  return intercept_rad_ + slope_rad_per_s_ * (t_s - t_ref_s_);
}

double CatchTrigger::ThresholdRad() const {
  return config_.target_rad - SpeedEstimate() * (config_.vision_delay_s + config_.catch_delay_s);
}

std::optional<double> CatchTrigger::PredictedFireTime() const {
  if (frames_.empty() || slope_rad_per_s_ <= 1e-6) return std::nullopt;
  return t_ref_s_ + (ThresholdRad() - intercept_rad_) / slope_rad_per_s_;
}

bool CatchTrigger::ShouldFire(double now_s) const {
  const auto t = PredictedFireTime();
  return t && now_s >= *t;
}

}  // namespace hst::core
