#include "core/vision_channel.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace hst::core {

VisionChannel::VisionChannel(double rate_Hz, double latency_s, double dt_s) : dt_s_(dt_s) {
  HST_ASSERT(rate_Hz > 0.0 && dt_s > 0.0 && latency_s >= 0.0 && "vision timing must be positive");
  period_steps_ = std::max(1L, std::lround(1.0 / (rate_Hz * dt_s)));
  latency_steps_ = std::lround(latency_s / dt_s);
}

void VisionChannel::Push(VisionFrame frame) {
  const long capture_step = std::lround(frame.capture_time_s / dt_s_);
  const long delivery_step = capture_step + latency_steps_;
  frame.delivery_time_s = delivery_step * dt_s_;
  in_flight_.emplace_back(delivery_step, frame);
}

std::optional<VisionFrame> VisionChannel::PopDelivered(long step) {
  if (in_flight_.empty() || in_flight_.front().first > step) return std::nullopt;
  VisionFrame f = in_flight_.front().second;
  in_flight_.pop_front();
  return f;
}

}  // namespace hst::core
