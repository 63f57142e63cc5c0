// Timing of the servo loop as the UI and the benchmark report it: achieved rate, period error
// percentiles and maximum, overruns.
//
// The period error of a tick is |actual interval since the previous tick - nominal period|. It
// goes into a fixed histogram of 1 us bins (up to 20 ms, the rest in an overflow bin), so
// recording a tick is O(1) and allocation-free; percentiles are read from the histogram every
// publish interval (default 0.25 s of loop time) into a plain LoopStats value.
#pragma once

#include <array>
#include <cstdint>

namespace hst::dev {

// clang-format off
struct LoopStats {
  std::uint64_t ticks = 0;               // ticks since the start (or the last reset)
  double rate_Hz = 0.0;                  // ticks per second over the last publish interval
  double period_error_p50_s = 0.0;       // median |interval - period|, s (1 us resolution)
  double period_error_p99_s = 0.0;       // 99th percentile, s
  double period_error_max_s = 0.0;       // largest seen, s (exact)
  std::uint64_t overruns = 0;            // ticks that started after the next deadline had passed
  std::uint64_t snapshot_drops = 0;      // snapshots the UI did not collect in time
};
// clang-format on

class LoopStatistics {
 public:
  explicit LoopStatistics(double period_s, double publish_interval_s = 0.25);

  void Reset();
  // a tick started at loop time t_s; `overrun` when it began after the following deadline
  void OnTick(double t_s, bool overrun);
  void OnSnapshotDropped() { ++snapshot_drops_; }

  // the figures as of the last publish (cheap to copy into every snapshot)
  const LoopStats& published() const { return published_; }
  // recompute the figures now (the benchmark calls this at the end of a run)
  void Publish(double t_s);

 private:
  static constexpr int kBins = 20000;  // 1 us bins: 0 .. 20 ms

  double PercentileSeconds(double fraction) const;

  // clang-format off
  double period_s_;
  double publish_interval_s_;
  std::array<std::uint32_t, kBins + 1> histogram_{};  // last bin: errors >= 20 ms
  std::uint64_t counted_ = 0;            // ticks in the histogram (all but the first)
  double max_error_s_ = 0.0;
  std::uint64_t ticks_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t snapshot_drops_ = 0;
  double last_tick_s_ = 0.0;
  double window_start_s_ = 0.0;          // start of the current rate window
  std::uint64_t window_ticks_ = 0;       // ticks in the current rate window
  LoopStats published_;
  // clang-format on
};

}  // namespace hst::dev
