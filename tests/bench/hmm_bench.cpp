// Baum-Welch timing at the thesis' size: 4 demonstrations x 3000 samples, K = 5 states, 15
// iterations (tol 0), for 8 channels (4 angles + 4 forces of the spinning hand) and 4 (one
// finger, as the thesis trains them). tests/bench/compare_numpy_hmm.py compares the same run
// against numpy.
#include "core/hmm.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

namespace {

// smooth multi-channel strokes with a different time warp per demo, plus noise
std::vector<Eigen::MatrixXd> SpinningLikeDemos(int count, int T, int D) {
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<Eigen::MatrixXd> out;
  for (int m = 0; m < count; ++m) {
    Eigen::MatrixXd s(T, D);
    const double warp = 0.85 + 0.1 * m;
    for (int t = 0; t < T; ++t) {
      const double u = std::pow(static_cast<double>(t) / (T - 1), warp);
      for (int d = 0; d < D; ++d) s(t, d) = std::sin(3.0 * u + 0.7 * d) + 0.3 * std::cos(7.0 * u * (d + 1)) + noise(rng);
    }
    out.push_back(s);
  }
  return out;
}

void BM_BaumWelch(benchmark::State& state) {
  const std::vector<Eigen::MatrixXd> data = SpinningLikeDemos(4, 3000, static_cast<int>(state.range(0)));
  hst::core::HmmOptions o;
  o.states = 5;
  o.tol = 0.0;
  o.max_iter = 15;
  for (auto _ : state) {
    hst::core::HmmFit fit = hst::core::FitHmm(data, o);
    benchmark::DoNotOptimize(fit.loglik);
  }
}
BENCHMARK(BM_BaumWelch)->Arg(8)->Arg(4)->ArgName("D")->Unit(benchmark::kMillisecond);

void BM_HmmForward3000(benchmark::State& state) {
  const std::vector<Eigen::MatrixXd> data = SpinningLikeDemos(4, 3000, 8);
  hst::core::HmmOptions o;
  o.states = 5;
  o.tol = 0.0;
  o.max_iter = 15;
  const hst::core::HiddenMarkovModel model = hst::core::FitHmm(data, o).model;
  for (auto _ : state) {
    hst::core::HmmForward f = hst::core::Forward(model, data[0]);
    benchmark::DoNotOptimize(f.loglik);
  }
}
BENCHMARK(BM_HmmForward3000)->Unit(benchmark::kMicrosecond);

}  // namespace
