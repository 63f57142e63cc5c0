#include "devices/loop_statistics.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace hst::dev {

LoopStatistics::LoopStatistics(double period_s, double publish_interval_s)
    : period_s_(period_s), publish_interval_s_(publish_interval_s) {
  HST_ASSERT(period_s > 0 && publish_interval_s > 0 && "loop statistics need a positive period and interval");
}

void LoopStatistics::Reset() {
  histogram_.fill(0);
  counted_ = 0;
  max_error_s_ = 0.0;
  ticks_ = 0;
  overruns_ = 0;
  snapshot_drops_ = 0;
  window_ticks_ = 0;
  published_ = LoopStats{};
}

void LoopStatistics::OnTick(double t_s, bool overrun) {
  if (ticks_ > 0) {
    const double error_s = std::abs((t_s - last_tick_s_) - period_s_);
    const double bin = std::floor(error_s * 1e6);
    histogram_[bin < kBins ? static_cast<int>(bin) : kBins] += 1;
    ++counted_;
    max_error_s_ = std::max(max_error_s_, error_s);
  } else {
    window_start_s_ = t_s;
  }
  ++ticks_;
  ++window_ticks_;
  if (overrun) ++overruns_;
  last_tick_s_ = t_s;
  if (t_s - window_start_s_ >= publish_interval_s_) Publish(t_s);
}

double LoopStatistics::PercentileSeconds(double fraction) const {
  if (counted_ == 0) return 0.0;
  // the smallest bin whose cumulative count reaches the rank; its upper edge, capped by the max
  const auto rank = static_cast<std::uint64_t>(std::ceil(fraction * static_cast<double>(counted_)));
  std::uint64_t cumulative = 0;
  for (int i = 0; i <= kBins; ++i) {
    cumulative += histogram_[i];
    if (cumulative >= rank) return std::min((i + 1) * 1e-6, max_error_s_);
  }
  return max_error_s_;
}

void LoopStatistics::Publish(double t_s) {
  const double window_s = t_s - window_start_s_;
  published_.ticks = ticks_;
  if (window_s > 0) published_.rate_Hz = static_cast<double>(window_ticks_ - 1) / window_s;
  published_.period_error_p50_s = PercentileSeconds(0.50);
  published_.period_error_p99_s = PercentileSeconds(0.99);
  published_.period_error_max_s = max_error_s_;
  published_.overruns = overruns_;
  published_.snapshot_drops = snapshot_drops_;
  // the next window starts with this tick
  window_start_s_ = t_s;
  window_ticks_ = 1;
}

}  // namespace hst::dev
