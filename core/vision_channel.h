// The top camera as the controller sees it: a frame every 1/rate seconds, each result arriving
// `latency` later (thesis: 12.5 Hz, T_v = 80 ms). Pure timing; what measures the angle (truth +
// noise, or a rendered image through aruco) is the back-end's business (devices/spinning).
#pragma once

#include <deque>
#include <optional>

namespace hst::core {

// clang-format off
struct VisionFrame {
  double capture_time_s = 0.0;     // when the image was taken
  double delivery_time_s = 0.0;    // when its result reached the controller
  double angle_rad = 0.0;          // measured disk angle, clockwise, unwrapped
  bool detected = false;           // false: the marker was not found in this frame
};
// clang-format on

// schedules captures on the 1 kHz step grid and delivers results after the latency
class VisionChannel {
 public:
  // period and latency are rounded to whole control steps of dt
  VisionChannel(double rate_Hz, double latency_s, double dt_s);

  // true when a frame is to be captured at control step `step` (t = step * dt)
  bool CaptureDue(long step) const { return step % period_steps_ == 0; }
  // queue a captured frame; its delivery time is set here
  void Push(VisionFrame frame);
  // the oldest frame whose delivery time has come at step `step`, if any
  std::optional<VisionFrame> PopDelivered(long step);

  double period_s() const { return period_steps_ * dt_s_; }
  double latency_s() const { return latency_steps_ * dt_s_; }

 private:
  double dt_s_;
  long period_steps_;
  long latency_steps_;
  std::deque<std::pair<long, VisionFrame>> in_flight_;  // (delivery step, frame)
};

}  // namespace hst::core
