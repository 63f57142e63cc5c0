// When to start the catch (thesis eq. 5.1): t_tr is the time t at which the vision-measured
// angle phi_bar_t reaches phi_d - omega (T_v + T_a).
//
// One frame is ~17 deg of rotation at 12.5 Hz, so waiting for a frame to cross the threshold
// would fire up to 80 ms late. The trigger therefore interpolates: a least-squares line through
// the latest frames (angle against delivery time, i.e. the measured signal as the controller
// sees it, latency included) gives phi_bar(t) between frames, and the catch fires at the first
// control step where the line reaches the threshold. omega is the line's slope (the online
// numerical differentiation the thesis mentions); with a single frame it is the nominal speed.
#pragma once

#include <optional>
#include <vector>

#include "core/vision_channel.h"

namespace hst::core {

// clang-format off
struct CatchTriggerConfig {
  double target_rad = 0.0;               // phi_d, clockwise
  double vision_delay_s = 0.08;          // T_v
  double catch_delay_s = 0.12;           // T_a (learned by ILC)
  int fit_frames = 4;                    // frames in the line fit
  double nominal_speed_rad_per_s = 3.65; // omega while fewer than two frames are available
  double fit_start_s = 0.0;              // frames captured earlier are ignored (still in contact)
};
// clang-format on

class CatchTrigger {
 public:
  explicit CatchTrigger(const CatchTriggerConfig& config);

  // a frame delivered to the controller; undetected frames and frames captured before
  // fit_start are ignored
  void AddFrame(const VisionFrame& frame);

  // omega used in eq. 5.1: the fitted slope, or the nominal speed; rad/s
  double SpeedEstimate() const;
  // phi_bar(t): the measured angle interpolated/extrapolated by the fitted line; nullopt
  // before the first usable frame
  std::optional<double> MeasuredAngleAt(double t_s) const;
  // phi_d - omega (T_v + T_a)
  double ThresholdRad() const;
  // the time the line reaches the threshold; nullopt without a frame or a positive speed
  std::optional<double> PredictedFireTime() const;
  bool ShouldFire(double now_s) const;

  int frames_used() const { return static_cast<int>(frames_.size()); }
  const CatchTriggerConfig& config() const { return config_; }

 private:
  void Fit();

  CatchTriggerConfig config_;
  std::vector<VisionFrame> frames_;  // the latest usable frames, at most fit_frames
  double intercept_rad_ = 0.0;       // line phi_bar(t) = intercept + slope * (t - t_ref)
  double slope_rad_per_s_ = 0.0;
  double t_ref_s_ = 0.0;
};

}  // namespace hst::core
