// The real-time servo loop on this machine: achieved rate and period error (|interval - 1 ms|)
// p50/p99/max, with and without another thread loading a core, while the loop does its real work
// (simulated Falcon physics, guidance PID along a path, safety filter, snapshots). Also the cost
// of one tick in virtual time. Target (issue 3): p99 <= 100 us under load.
//
//   build/release/tests/bench/servo_loop_bench                 all
//   build/release/tests/bench/servo_loop_bench --benchmark_filter=Realtime
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <thread>
#include <vector>

#include "devices/servo_loop.h"
#include "devices/simulated_falcon.h"

namespace {

using hst::dev::ServoCommand;
using hst::dev::ServoConfig;
using hst::dev::ServoLoop;
using hst::dev::ServoSnapshot;
using hst::dev::SimulatedFalcon;

hst::core::ReferenceTrajectory Path(double duration_s) {
  const int n = 400;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, duration_s);
  Eigen::MatrixXd p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * t[i] / duration_s;
    p.row(i) << 0.01 * std::sin(2 * a), 0.03 * std::cos(a), 0.02 * std::sin(a);
  }
  return hst::core::ReferenceTrajectory::FromSamples(t, p);
}

// a thread that keeps one core busy until told to stop
class CoreLoad {
 public:
  explicit CoreLoad(int cpu) {
    thread_ = std::thread([this] {
      volatile double x = 1.0;
      while (!stop_.load(std::memory_order_relaxed)) {
        for (int i = 0; i < 1000; ++i) x = std::sqrt(x * 1.0000001 + 1.0);
      }
    });
    if (cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(cpu, &set);
      pthread_setaffinity_np(thread_.native_handle(), sizeof(set), &set);
    }
  }
  ~CoreLoad() {
    stop_.store(true);
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// arg 0: load (0 none, 1 a thread loading another core, 2 a thread on the servo's own core)
// arg 1: busy-wait before each deadline, us (ServoConfig::spin_before_deadline_s)
void BM_ServoLoopRealtime(benchmark::State& state) {
  const int load = static_cast<int>(state.range(0));
  const double spin_s = static_cast<double>(state.range(1)) * 1e-6;
  const double run_s = 10.0;  // 10 000 ticks per configuration
  std::vector<double> intervals_s;
  hst::dev::LoopStats stats;
  bool realtime = false;
  for (auto _ : state) {
    SimulatedFalcon falcon;
    falcon.Open(nullptr);
    ServoConfig config;
    config.safety.max_lateness_s = 1.0;  // measure, don't fault
    config.cpu = load == 2 ? 0 : 1;     // load 2: the loader shares the servo's core
    config.snapshot_capacity = 8192;
    config.spin_before_deadline_s = spin_s;
    ServoLoop loop(falcon, config);
    loop.SetTrajectory(Path(2.0));
    hst::core::GuidanceOptions guidance;
    guidance.approach_min_s = 0.2;
    CoreLoad* loader = load == 0 ? nullptr : new CoreLoad(0);
    std::string error;
    if (!loop.Start(&error)) {
      state.SkipWithError(error.c_str());
      delete loader;
      return;
    }
    realtime = loop.realtime_scheduling();
    std::vector<ServoSnapshot> snapshots;
    snapshots.reserve(static_cast<std::size_t>(run_s * 1100));
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(run_s);
    int next_guidance = 0;
    while (std::chrono::steady_clock::now() < until) {
      // keep the loop doing guidance work the whole time
      if (snapshots.empty() || snapshots.size() / 3000 >= static_cast<std::size_t>(next_guidance)) {
        loop.Send(ServoCommand::StartGuidance(guidance));
        ++next_guidance;
      }
      loop.DrainSnapshots(&snapshots);
      std::this_thread::sleep_for(std::chrono::milliseconds(16));
    }
    loop.Stop();
    loop.DrainSnapshots(&snapshots);
    delete loader;
    ServoSnapshot last;
    loop.Latest(&last);
    stats = last.stats;
    // exact figures from the tick times, skipping the first 100 ms (thread start-up)
    for (std::size_t i = 1; i < snapshots.size(); ++i) {
      if (snapshots[i - 1].t_s < 0.1) continue;
      intervals_s.push_back(snapshots[i].t_s - snapshots[i - 1].t_s);
    }
  }
  if (intervals_s.empty()) {
    state.SkipWithError("no ticks");
    return;
  }
  std::vector<double> error_us;
  double sum_s = 0.0;
  for (double dt : intervals_s) {
    error_us.push_back(std::abs(dt - 0.001) * 1e6);
    sum_s += dt;
  }
  std::sort(error_us.begin(), error_us.end());
  auto percentile = [&](double p) {
    return error_us[std::min(error_us.size() - 1, static_cast<std::size_t>(p * static_cast<double>(error_us.size())))];
  };
  state.counters["rate_Hz"] = static_cast<double>(intervals_s.size()) / sum_s;
  state.counters["p50_us"] = percentile(0.50);
  state.counters["p99_us"] = percentile(0.99);
  state.counters["max_us"] = error_us.back();
  state.counters["overruns"] = static_cast<double>(stats.overruns);
  state.counters["ticks"] = static_cast<double>(intervals_s.size() + 1);
  state.counters["sched_fifo"] = realtime ? 1.0 : 0.0;
}
BENCHMARK(BM_ServoLoopRealtime)
    ->ArgNames({"load", "spin_us"})
    ->ArgsProduct({{0, 1, 2}, {0, 100}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// the platform's floor: the same absolute-deadline sleep at 1 kHz with SCHED_FIFO and no work at
// all (what cyclictest measures), so the loop's figures can be read against it. Arg: load as above
void BM_TimerBaseline(benchmark::State& state) {
  const int load = static_cast<int>(state.range(0));
  std::vector<double> error_us;
  for (auto _ : state) {
    CoreLoad* loader = load == 0 ? nullptr : new CoreLoad(0);
    std::thread timer([&] {
      sched_param param{};
      param.sched_priority = 80;
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(load == 2 ? 0 : 1, &set);
      pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
      timespec ts{};
      clock_gettime(CLOCK_MONOTONIC, &ts);
      std::int64_t deadline = ts.tv_sec * 1000000000LL + ts.tv_nsec, previous = -1;
      for (int i = 0; i < 5000; ++i) {
        deadline += 1000000;
        const timespec wake{static_cast<time_t>(deadline / 1000000000), static_cast<long>(deadline % 1000000000)};
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
        clock_gettime(CLOCK_MONOTONIC, &ts);
        const std::int64_t now = ts.tv_sec * 1000000000LL + ts.tv_nsec;
        if (previous >= 0 && i > 100) error_us.push_back(std::abs(static_cast<double>(now - previous) - 1e6) * 1e-3);
        previous = now;
      }
    });
    timer.join();
    delete loader;
  }
  std::sort(error_us.begin(), error_us.end());
  state.counters["p50_us"] = error_us[error_us.size() / 2];
  state.counters["p99_us"] = error_us[error_us.size() * 99 / 100];
  state.counters["max_us"] = error_us.back();
}
BENCHMARK(BM_TimerBaseline)->ArgName("load")->Arg(0)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// the work of one tick (virtual time: no sleeping), guidance active
void BM_ServoTickVirtual(benchmark::State& state) {
  SimulatedFalcon falcon;
  falcon.Open(nullptr);
  ServoConfig config;
  config.snapshot_capacity = 0;
  ServoLoop loop(falcon, config);
  loop.SetTrajectory(Path(2.0));
  hst::core::GuidanceOptions guidance;
  long ticks = 0;
  for (auto _ : state) {
    if (ticks++ % 3000 == 0) loop.Send(ServoCommand::StartGuidance(guidance));
    loop.Step(0.001);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ServoTickVirtual);

}  // namespace
