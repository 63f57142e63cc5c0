// DTW timing: 3000 x 3000 samples of 8 channels (the thesis' spinning-hand demos: 3 s at 1 kHz,
// 4 angles + 4 forces). Target: <= 25 ms with the path.
#include "core/dtw.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

namespace {

Eigen::MatrixXd Demo(int T, int C, double warp, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  Eigen::MatrixXd m(T, C);
  for (int i = 0; i < T; ++i) {
    const double t = std::pow(static_cast<double>(i) / (T - 1), warp);
    for (int c = 0; c < C; ++c) m(i, c) = std::sin(6.0 * t + c) + noise(rng);
  }
  return m;
}

void BM_DtwPath(benchmark::State& state) {
  const int T = static_cast<int>(state.range(0));
  const Eigen::MatrixXd a = Demo(T, 8, 1.0, 1), b = Demo(T, 8, 1.2, 2);
  for (auto _ : state) {
    hst::core::DtwResult r = hst::core::Dtw(a, b);
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["cells/s"] = benchmark::Counter(double(T) * T, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DtwPath)->Arg(3000)->Unit(benchmark::kMillisecond);

void BM_DtwCostOnly(benchmark::State& state) {
  const int T = static_cast<int>(state.range(0));
  const Eigen::MatrixXd a = Demo(T, 8, 1.0, 1), b = Demo(T, 8, 1.2, 2);
  for (auto _ : state) benchmark::DoNotOptimize(hst::core::DtwCost(a, b));
}
BENCHMARK(BM_DtwCostOnly)->Arg(3000)->Unit(benchmark::kMillisecond);

// a 10 % Sakoe-Chiba band
void BM_DtwPathBand300(benchmark::State& state) {
  const int T = static_cast<int>(state.range(0));
  const Eigen::MatrixXd a = Demo(T, 8, 1.0, 1), b = Demo(T, 8, 1.2, 2);
  for (auto _ : state) {
    hst::core::DtwResult r = hst::core::Dtw(a, b, {300});
    benchmark::DoNotOptimize(r.cost);
  }
}
BENCHMARK(BM_DtwPathBand300)->Arg(3000)->Unit(benchmark::kMillisecond);

}  // namespace
