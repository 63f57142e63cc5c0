// EM, k-means and component-count selection on the sizes of the paper (5 demos x 40 samples,
// D=4, K=7) and of the thesis (4 demos x 3000 samples, D=9, K=5).
//
// Build and run with the release preset:
//   cmake --preset release && cmake --build build/release --target em_bench
//   build/release/tests/bench/em_bench
// HST_ISA=baseline|avx2 narrows the vector instructions of the EM inner loop.
//
// The EM benchmarks report the time per iteration and the floating-point floor ratio: the
// measured time over the time N K D^2 multiply-adds (the E-step's triangular solves plus the
// M-step's scatter matrices) take at this core's peak multiply-add rate, which
// BM_PeakMultiplyAdd measures with independent fused multiply-adds in registers of the width
// the EM loop uses.
#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <ctime>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/direction_change.h"
#include "core/em.h"
#include "core/kmeans.h"
#include "core/mixture_pass.h"
#include "core/model_selection.h"

namespace hst::core {
namespace {

// ---- synthetic demonstrations ----

// demos of one multi-stroke gesture [t, channels...]: minimum-jerk strokes between 7 waypoints,
// per-demo timing warp, amplitude and noise (as tests/bench/compare_sklearn.py does)
std::vector<Eigen::MatrixXd> GestureDemos(int demos, int samples, int channels, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd way(7, channels);
  for (int i = 0; i < way.size(); ++i) way.data()[i] = 0.05 * g(rng);
  std::vector<Eigen::MatrixXd> out;
  for (int m = 0; m < demos; ++m) {
    const double warp_amp = 0.03 * g(rng), scale = 1.0 + 0.05 * g(rng);
    Eigen::MatrixXd d(samples, 1 + channels);
    for (int i = 0; i < samples; ++i) {
      const double t = static_cast<double>(i) / (samples - 1);
      const double w = std::clamp(t + warp_amp * std::sin(2.0 * std::numbers::pi * t), 0.0, 1.0) * 6.0;
      const int seg = std::min(static_cast<int>(w), 5);
      const double u = w - seg, s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
      d(i, 0) = i * 0.025;
      for (int c = 0; c < channels; ++c)
        d(i, 1 + c) = scale * (way(seg, c) + s * (way(seg + 1, c) - way(seg, c))) + 0.002 * g(rng);
    }
    out.push_back(d);
  }
  return out;
}

Eigen::MatrixXd Stack(const std::vector<Eigen::MatrixXd>& demos) {
  Eigen::Index n = 0;
  for (const auto& d : demos) n += d.rows();
  Eigen::MatrixXd all(n, demos[0].cols());
  Eigen::Index row = 0;
  for (const auto& d : demos) {
    all.middleRows(row, d.rows()) = d;
    row += d.rows();
  }
  return all;
}

// ---- the peak multiply-add rate of one core ----

constexpr int kChains = 12;  // independent accumulators: more than latency x throughput

__attribute__((target("avx512f,fma"), noinline)) double PeakAvx512(long rounds) {
  __m512d a[kChains];
  const __m512d b = _mm512_set1_pd(0.9999999), c = _mm512_set1_pd(1e-7);
  for (int j = 0; j < kChains; ++j) a[j] = _mm512_set1_pd(j);
  for (long i = 0; i < rounds; ++i)
    for (int j = 0; j < kChains; ++j) a[j] = _mm512_fmadd_pd(a[j], b, c);
  __m512d s = a[0];
  for (int j = 1; j < kChains; ++j) s = _mm512_add_pd(s, a[j]);
  double lanes[8];
  _mm512_storeu_pd(lanes, s);
  return lanes[0] + lanes[1] + lanes[2] + lanes[3] + lanes[4] + lanes[5] + lanes[6] + lanes[7];
}

__attribute__((target("avx2,fma"), noinline)) double PeakAvx2(long rounds) {
  __m256d a[kChains];
  const __m256d b = _mm256_set1_pd(0.9999999), c = _mm256_set1_pd(1e-7);
  for (int j = 0; j < kChains; ++j) a[j] = _mm256_set1_pd(j);
  for (long i = 0; i < rounds; ++i)
    for (int j = 0; j < kChains; ++j) a[j] = _mm256_fmadd_pd(a[j], b, c);
  __m256d s = a[0];
  for (int j = 1; j < kChains; ++j) s = _mm256_add_pd(s, a[j]);
  double lanes[4];
  _mm256_storeu_pd(lanes, s);
  return lanes[0] + lanes[1] + lanes[2] + lanes[3];
}

__attribute__((noinline)) double PeakBaseline(long rounds) {
  __m128d a[kChains];
  const __m128d b = _mm_set1_pd(0.9999999), c = _mm_set1_pd(1e-7);
  for (int j = 0; j < kChains; ++j) a[j] = _mm_set1_pd(j);
  for (long i = 0; i < rounds; ++i)
    for (int j = 0; j < kChains; ++j) a[j] = _mm_add_pd(_mm_mul_pd(a[j], b), c);
  __m128d s = a[0];
  for (int j = 1; j < kChains; ++j) s = _mm_add_pd(s, a[j]);
  double lanes[2];
  _mm_storeu_pd(lanes, s);
  return lanes[0] + lanes[1];
}

int Lanes(MixturePassIsa isa) { return isa == MixturePassIsa::kAvx512 ? 8 : isa == MixturePassIsa::kAvx2 ? 4 : 2; }

double RunPeak(MixturePassIsa isa, long rounds) {
  switch (isa) {
    case MixturePassIsa::kAvx512: return PeakAvx512(rounds);
    case MixturePassIsa::kAvx2: return PeakAvx2(rounds);
    case MixturePassIsa::kBaseline: return PeakBaseline(rounds);
  }
  return 0.0;
}

// this thread's CPU time, the clock Google Benchmark's rates use
double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// multiply-adds per second, best of a few short runs
double PeakMultiplyAddsPerSecond(MixturePassIsa isa) {
  static double cached[3] = {0.0, 0.0, 0.0};
  double& best = cached[static_cast<int>(isa)];
  if (best > 0.0) return best;
  const long rounds = 20'000'000;
  for (int r = 0; r < 5; ++r) {
    const double t0 = ThreadSeconds();
    benchmark::DoNotOptimize(RunPeak(isa, rounds));
    best = std::max(best, static_cast<double>(rounds) * kChains * Lanes(isa) / (ThreadSeconds() - t0));
  }
  return best;
}

void BM_PeakMultiplyAdd(benchmark::State& state) {
  const MixturePassIsa isa = BestMixturePassIsa();
  const long rounds = 1'000'000;
  for (auto _ : state) benchmark::DoNotOptimize(RunPeak(isa, rounds));
  state.counters["Gmadd_per_s"] = PeakMultiplyAddsPerSecond(isa) / 1e9;
  state.SetLabel(MixturePassIsaName(isa));
}
BENCHMARK(BM_PeakMultiplyAdd);

// ---- EM from a fixed start, a fixed iteration count ----

void RunEm(benchmark::State& state, int demos, int samples, int channels, int k, int iterations) {
  const Eigen::MatrixXd x = Stack(GestureDemos(demos, samples, channels, 20130709));
  EmOptions start;
  start.components = k;
  start.init = EmInit::kTimeBins;
  start.max_iter = 0;
  EmOptions o;
  o.components = k;
  o.init = EmInit::kGiven;
  o.initial = FitGaussianMixture(x, start).model;
  o.tol = 0.0;
  o.max_iter = iterations;
  double cpu = 0.0;
  for (auto _ : state) {
    const double t0 = ThreadSeconds();
    benchmark::DoNotOptimize(FitGaussianMixture(x, o).loglik);
    cpu += ThreadSeconds() - t0;
  }

  // per EM iteration, from this thread's CPU time (the fit's set-up and final scoring pass
  // included, so slightly pessimistic)
  const double per_iter = cpu / static_cast<double>(state.iterations()) / iterations;
  const double n = static_cast<double>(x.rows()), d = static_cast<double>(x.cols());
  const double madds = n * k * d * d;
  const MixturePassIsa isa = BestMixturePassIsa();
  state.counters["us_per_iter"] = per_iter * 1e6;
  state.counters["Gmadd_per_s"] = madds / per_iter / 1e9;
  state.counters["floor_ratio"] = per_iter / (madds / PeakMultiplyAddsPerSecond(isa));
  state.SetLabel(MixturePassIsaName(isa));
}

void BM_EmPaper_5x40_D4_K7(benchmark::State& state) { RunEm(state, 5, 40, 3, 7, 100); }
BENCHMARK(BM_EmPaper_5x40_D4_K7)->Unit(benchmark::kMicrosecond);

void BM_EmThesis_4x3000_D9_K5(benchmark::State& state) { RunEm(state, 4, 3000, 8, 5, 50); }
BENCHMARK(BM_EmThesis_4x3000_D9_K5)->Unit(benchmark::kMillisecond);

// ---- scoring, k-means, the direction estimate, the selection strategies ----

void BM_LogLikelihood_4x3000_D9_K5(benchmark::State& state) {
  const Eigen::MatrixXd x = Stack(GestureDemos(4, 3000, 8, 1));
  EmOptions o;
  o.components = 5;
  o.init = EmInit::kTimeBins;
  const GaussianMixture m = FitGaussianMixture(x, o).model;
  for (auto _ : state) benchmark::DoNotOptimize(EvaluateLogLikelihood(m, x).total);
}
BENCHMARK(BM_LogLikelihood_4x3000_D9_K5)->Unit(benchmark::kMicrosecond);

void BM_KMeans_4x3000_D9_K5(benchmark::State& state) {
  const Eigen::MatrixXd x = Stack(GestureDemos(4, 3000, 8, 2));
  KMeansOptions o;
  o.clusters = 5;
  for (auto _ : state) benchmark::DoNotOptimize(KMeans(x, o).inertia);
}
BENCHMARK(BM_KMeans_4x3000_D9_K5)->Unit(benchmark::kMillisecond);

void BM_DirectionEstimate_5x40(benchmark::State& state) {
  const std::vector<Eigen::MatrixXd> demos = GestureDemos(5, 40, 3, 3);
  for (auto _ : state) benchmark::DoNotOptimize(EstimateComponentsByDirection(demos, DirectionOptions{}).K);
}
BENCHMARK(BM_DirectionEstimate_5x40)->Unit(benchmark::kMicrosecond);

// the CLI's `select` on the paper's size: direction, sweep K=1..10 (3 restarts), incremental
void BM_SelectAll_5x40_D4_Kmax10(benchmark::State& state) {
  const std::vector<Eigen::MatrixXd> demos = GestureDemos(5, 40, 3, 4);
  SelectionOptions o;
  o.kmax = 10;
  for (auto _ : state) benchmark::DoNotOptimize(SelectComponentCount(demos, o).K);
}
BENCHMARK(BM_SelectAll_5x40_D4_Kmax10)->Unit(benchmark::kMillisecond);

// a BIC sweep K=1..8 on the thesis' size, one k-means start per K
void BM_Sweep_4x3000_D9_Kmax8(benchmark::State& state) {
  const Eigen::MatrixXd x = Stack(GestureDemos(4, 3000, 8, 5));
  SelectionOptions o;
  o.kmax = 8;
  o.restarts = 1;
  for (auto _ : state) benchmark::DoNotOptimize(SweepCriteria(x, o).chosen.bic);
}
BENCHMARK(BM_Sweep_4x3000_D9_Kmax8)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace hst::core
