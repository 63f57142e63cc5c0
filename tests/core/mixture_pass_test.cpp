// The mixture pass against a direct evaluation, for every instruction set this CPU runs, for
// fixed-size and dynamic dimensions and for point counts that do and do not fill a tile.
#include "core/mixture_pass.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <numbers>
#include <ostream>
#include <random>
#include <vector>

#include "core/gaussian.h"

namespace hst::core {

// test names and failure messages say "avx2", not a byte dump (found by argument-dependent lookup)
void PrintTo(MixturePassIsa isa, std::ostream* os) { *os << MixturePassIsaName(isa); }

namespace {

struct Case {
  int d;
  int k;
  int n;
};

Eigen::MatrixXd RandomSpd(int d, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd a(d, d);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) a(i, j) = g(rng);
  return a * a.transpose() / d + 0.1 * Eigen::MatrixXd::Identity(d, d);
}

class MixturePassTest : public ::testing::TestWithParam<MixturePassIsa> {};

TEST_P(MixturePassTest, MatchesDirectEvaluation) {
  const MixturePassFn pass = MixturePassFor(GetParam());
  if (pass == nullptr) GTEST_SKIP() << "this CPU or build lacks " << MixturePassIsaName(GetParam());

  for (const Case& c : {Case{1, 2, 5}, Case{3, 1, 37}, Case{4, 7, 200}, Case{7, 3, 50}, Case{9, 5, 601}, Case{10, 2, 300}, Case{12, 3, 130}}) {
    SCOPED_TRACE(::testing::Message() << "D=" << c.d << " K=" << c.k << " N=" << c.n);
    std::mt19937_64 rng(c.d * 100 + c.k);
    std::normal_distribution<double> g;
    const int padded = (c.n + kMixturePassMaxLanes - 1) / kMixturePassMaxLanes * kMixturePassMaxLanes;

    // mixture: random means, covariances and weights, one component far away so that its
    // responsibilities underflow for most points
    std::vector<GaussianDensity> dens(c.k);
    Eigen::VectorXd w = Eigen::VectorXd::Random(c.k).array().abs() + 0.1;
    w /= w.sum();
    std::vector<double> log_const(c.k), means(c.k * c.d), lower(c.k * c.d * c.d, 0.0), inv(c.k * c.d), shifts(c.k * c.d);
    for (int k = 0; k < c.k; ++k) {
      Eigen::VectorXd mu(c.d);
      for (int i = 0; i < c.d; ++i) mu(i) = 2.0 * g(rng) + (k == c.k - 1 && c.k > 1 ? 60.0 : 0.0);
      ASSERT_TRUE(dens[k].Set(mu, RandomSpd(c.d, rng)));
      log_const[k] = std::log(w(k)) - 0.5 * (c.d * std::log(2 * std::numbers::pi) + dens[k].log_det());
      for (int i = 0; i < c.d; ++i) {
        means[k * c.d + i] = mu(i);
        shifts[k * c.d + i] = mu(i) + 0.25 * g(rng);
        inv[k * c.d + i] = 1.0 / dens[k].cholesky_lower()(i, i);
        for (int j = 0; j <= i; ++j) lower[(k * c.d + i) * c.d + j] = dens[k].cholesky_lower()(i, j);
      }
    }
    Eigen::MatrixXd x(c.d, c.n);
    for (int p = 0; p < c.n; ++p)
      for (int i = 0; i < c.d; ++i) x(i, p) = 2.0 * g(rng);

    const int tiles = (padded + kMixturePassTile - 1) / kMixturePassTile;
    std::vector<double> data(MixturePassOffset(c.d, tiles * kMixturePassTile, 0)), mask(padded);
    for (int i = 0; i < c.d; ++i)
      for (int p = 0; p < padded; ++p) data[MixturePassOffset(c.d, p, i)] = x(i, p < c.n ? p : c.n - 1);
    for (int p = 0; p < padded; ++p) mask[p] = p < c.n ? 1.0 : 0.0;

    std::vector<double> scratch_storage(MixturePassScratchSize(c.d, c.k) + 8);
    double* scratch = scratch_storage.data();
    while (reinterpret_cast<std::uintptr_t>(scratch) % 64 != 0) ++scratch;
    std::vector<double> point_ll(padded), resp(c.k * padded), rsum(c.k), first(c.k * c.d), second(c.k * c.d * c.d);

    MixturePassInput in;
    in.dim = c.d;
    in.components = c.k;
    in.points = padded;
    in.data = data.data();
    in.mask = mask.data();
    in.log_const = log_const.data();
    in.means = means.data();
    in.lower = lower.data();
    in.inv_diag = inv.data();
    in.shifts = shifts.data();
    MixturePassOutput out;
    out.point_loglik = point_ll.data();
    out.resp = resp.data();
    out.resp_sum = rsum.data();
    out.first = first.data();
    out.second = second.data();
    out.scratch = scratch;
    pass(in, out);

    // direct: log-sum-exp in long double, moments by plain sums
    long double total = 0.0L;
    Eigen::MatrixXd r_direct(c.k, c.n);
    for (int p = 0; p < c.n; ++p) {
      std::vector<long double> lp(c.k);
      long double top = -INFINITY;
      for (int k = 0; k < c.k; ++k) {
        lp[k] = std::log(static_cast<long double>(w(k))) + dens[k].LogDensity(x.col(p));
        top = std::max(top, lp[k]);
      }
      long double s = 0.0L;
      for (int k = 0; k < c.k; ++k) s += std::exp(lp[k] - top);
      const long double ll = top + std::log(s);
      total += ll;
      EXPECT_NEAR(point_ll[p], static_cast<double>(ll), 1e-12 * (1.0 + std::abs(static_cast<double>(ll))));
      for (int k = 0; k < c.k; ++k) {
        r_direct(k, p) = static_cast<double>(std::exp(lp[k] - ll));
        EXPECT_NEAR(resp[k * padded + p], r_direct(k, p), 1e-13);
      }
    }
    EXPECT_NEAR(out.loglik, static_cast<double>(total), 1e-12 * std::abs(static_cast<double>(total)));
    for (int p = c.n; p < padded; ++p)
      for (int k = 0; k < c.k; ++k) EXPECT_EQ(resp[k * padded + p], 0.0) << "padding must carry no weight";

    for (int k = 0; k < c.k; ++k) {
      const Eigen::Map<const Eigen::VectorXd> shift(shifts.data() + k * c.d, c.d);
      const Eigen::MatrixXd s = x.colwise() - shift;
      const Eigen::VectorXd rk = r_direct.row(k).transpose();
      const double scale = 1.0 + rk.sum();
      EXPECT_NEAR(rsum[k], rk.sum(), 1e-12 * scale);
      const Eigen::VectorXd f = s * rk;
      const Eigen::MatrixXd sec = s * rk.asDiagonal() * s.transpose();
      for (int i = 0; i < c.d; ++i) {
        EXPECT_NEAR(first[k * c.d + i], f(i), 1e-11 * scale * 10);
        for (int j = 0; j < c.d; ++j) EXPECT_NEAR(second[(k * c.d + i) * c.d + j], sec(i, j), 1e-11 * scale * 100);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryInstructionSet, MixturePassTest,
                         ::testing::Values(MixturePassIsa::kBaseline, MixturePassIsa::kAvx2, MixturePassIsa::kAvx512),
                         [](const ::testing::TestParamInfo<MixturePassIsa>& info) {
                           return std::string(MixturePassIsaName(info.param));
                         });

TEST(MixturePass, TheBestPassIsOneThisCpuRuns) {
  EXPECT_NE(BestMixturePass(), nullptr);
  EXPECT_EQ(BestMixturePass(), MixturePassFor(BestMixturePassIsa()));
  EXPECT_NE(MixturePassFor(MixturePassIsa::kBaseline), nullptr);
}

}  // namespace
}  // namespace hst::core
