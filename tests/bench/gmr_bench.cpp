// GMR timing: one query and a 40-step reproduction of a K = 7, D = 4 model (time -> x, y, z), the
// paper's setting (it reports 3.6 ms for the reproduction). Targets: <= 0.5 us and <= 10 us.
#include "core/gmr.h"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

hst::core::GaussianMixture PaperSizedModel() {
  const int K = 7;
  hst::core::GaussianMixture g;
  g.weights = Eigen::VectorXd::Constant(K, 1.0 / K);
  g.means.resize(K, 4);
  for (int k = 0; k < K; ++k) {
    const double t = (k + 0.5) / K;
    g.means.row(k) << t, 0.05 * std::sin(6.0 * t), 0.03 * std::cos(6.0 * t), 0.02 * t;
    Eigen::Matrix4d S;
    S << 0.005, 0.0004, -0.0002, 0.0001,  //
        0.0004, 0.0004, 0.00002, 0.0,     //
        -0.0002, 0.00002, 0.0003, 0.00001,  //
        0.0001, 0.0, 0.00001, 0.0002;
    g.covariances.push_back(S);
  }
  return g;
}

void BM_GmrQuery(benchmark::State& state) {
  hst::core::GmrQuery q{hst::core::GaussianMixtureRegression(PaperSizedModel())};
  Eigen::VectorXd x(1), mean(3);
  Eigen::Matrix3d cov;
  double t = 0.0;
  for (auto _ : state) {
    x(0) = t;
    q.Query(x, mean, cov);
    benchmark::DoNotOptimize(mean.data());
    benchmark::DoNotOptimize(cov.data());
    t = t > 1.0 ? 0.0 : t + 0.001;
  }
}
BENCHMARK(BM_GmrQuery);

void BM_GmrQueryMean(benchmark::State& state) {
  hst::core::GmrQuery q{hst::core::GaussianMixtureRegression(PaperSizedModel())};
  Eigen::VectorXd x(1), mean(3);
  double t = 0.0;
  for (auto _ : state) {
    x(0) = t;
    q.QueryMean(x, mean);
    benchmark::DoNotOptimize(mean.data());
    t = t > 1.0 ? 0.0 : t + 0.001;
  }
}
BENCHMARK(BM_GmrQueryMean);

// 40 steps through one reused query object, writing into preallocated outputs
void BM_Gmr40Steps(benchmark::State& state) {
  hst::core::GmrQuery q{hst::core::GaussianMixtureRegression(PaperSizedModel())};
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(40, 0.0, 1.0);
  Eigen::MatrixXd means(3, 40), covs(3, 3 * 40);
  for (auto _ : state) {
    for (int i = 0; i < 40; ++i) q.Query(t.segment(i, 1), means.col(i), covs.middleCols(3 * i, 3));
    benchmark::DoNotOptimize(means.data());
    benchmark::DoNotOptimize(covs.data());
  }
}
BENCHMARK(BM_Gmr40Steps);

// the batch API, including the allocation of its result (what the CLI's reproduce calls)
void BM_GmrReproduce40(benchmark::State& state) {
  const hst::core::GaussianMixtureRegression gmr(PaperSizedModel());
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(40, 0.0, 1.0);
  for (auto _ : state) {
    hst::core::GmrResult r = gmr.Reproduce(t);
    benchmark::DoNotOptimize(r.means.data());
  }
}
BENCHMARK(BM_GmrReproduce40);

// precomputation, once per model
void BM_GmrPrecompute(benchmark::State& state) {
  const hst::core::GaussianMixture g = PaperSizedModel();
  for (auto _ : state) {
    hst::core::GaussianMixtureRegression gmr(g);
    benchmark::DoNotOptimize(&gmr);
  }
}
BENCHMARK(BM_GmrPrecompute);

}  // namespace
