#include "core/gmr.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <numbers>

namespace hst::core {
namespace {

GaussianMixture OneGaussian2D() {
  GaussianMixture g;
  g.weights = Eigen::VectorXd::Ones(1);
  g.means = Eigen::RowVector2d(1.0, 2.0);
  Eigen::Matrix2d S;
  S << 2.0, 0.6, 0.6, 1.0;
  g.covariances = {S};
  return g;
}

// two components in D = 3 (time, x, y) with correlated blocks
GaussianMixture TwoComponents3D() {
  GaussianMixture g;
  g.weights = Eigen::Vector2d(0.3, 0.7);
  g.means.resize(2, 3);
  g.means << 0.2, 1.0, -1.0,  //
      0.7, -0.5, 2.0;
  Eigen::Matrix3d S0;
  S0 << 0.04, 0.01, -0.005,  //
      0.01, 0.30, 0.05,      //
      -0.005, 0.05, 0.20;
  Eigen::Matrix3d S1;
  S1 << 0.02, -0.004, 0.003,  //
      -0.004, 0.10, -0.02,    //
      0.003, -0.02, 0.50;
  g.covariances = {S0, S1};
  return g;
}

GmrOptions Split(std::vector<int> inputs, std::vector<int> outputs = {},
                 GmrCovariance mode = GmrCovariance::kTotal) {
  GmrOptions o;
  o.inputs = std::move(inputs);
  o.outputs = std::move(outputs);
  o.covariance = mode;
  return o;
}

// the textbook formulas with explicit inverses, as an independent reference
struct Direct {
  Eigen::VectorXd h, mean;
  Eigen::MatrixXd total, within;
};
Direct DirectGmr(const GaussianMixture& g, const std::vector<int>& in, const std::vector<int>& out,
                 const Eigen::VectorXd& x) {
  const int K = g.K();
  const int I = static_cast<int>(in.size());
  const int O = static_cast<int>(out.size());
  auto pick = [](const Eigen::MatrixXd& M, const std::vector<int>& r, const std::vector<int>& c) {
    Eigen::MatrixXd B(r.size(), c.size());
    for (size_t i = 0; i < r.size(); ++i)
      for (size_t j = 0; j < c.size(); ++j) B(i, j) = M(r[i], c[j]);
    return B;
  };
  Direct d;
  d.h.resize(K);
  std::vector<Eigen::VectorXd> m(K);
  std::vector<Eigen::MatrixXd> S(K);
  for (int k = 0; k < K; ++k) {
    const Eigen::MatrixXd& C = g.covariances[k];
    Eigen::VectorXd mu_i(I), mu_o(O);
    for (int i = 0; i < I; ++i) mu_i(i) = g.means(k, in[i]);
    for (int o = 0; o < O; ++o) mu_o(o) = g.means(k, out[o]);
    const Eigen::MatrixXd Sii = pick(C, in, in), Soi = pick(C, out, in), Soo = pick(C, out, out);
    const Eigen::VectorXd dx = x - mu_i;
    d.h(k) = g.weights(k) * std::exp(-0.5 * dx.dot(Sii.inverse() * dx)) /
             std::sqrt(std::pow(2.0 * std::numbers::pi, I) * Sii.determinant());
    m[k] = mu_o + Soi * Sii.inverse() * dx;
    S[k] = Soo - Soi * Sii.inverse() * Soi.transpose();
  }
  // one component answers alone even where its density underflows
  d.h = K == 1 ? Eigen::VectorXd::Ones(1) : Eigen::VectorXd(d.h / d.h.sum());
  d.mean = Eigen::VectorXd::Zero(O);
  d.total = Eigen::MatrixXd::Zero(O, O);
  d.within = Eigen::MatrixXd::Zero(O, O);
  for (int k = 0; k < K; ++k) d.mean += d.h(k) * m[k];
  for (int k = 0; k < K; ++k) {
    d.total += d.h(k) * (S[k] + m[k] * m[k].transpose());
    d.within += d.h(k) * d.h(k) * S[k];
  }
  d.total -= d.mean * d.mean.transpose();
  return d;
}

TEST(Gmr, OneGaussianGivesTheAnalyticConditional) {
  for (GmrCovariance mode : {GmrCovariance::kTotal, GmrCovariance::kWithinComponent}) {
    GmrQuery q{GaussianMixtureRegression(OneGaussian2D(), Split({0}, {}, mode))};
    Eigen::VectorXd mean(1);
    Eigen::MatrixXd cov(1, 1);
    for (double t : {-3.0, 0.0, 1.0, 2.5, 40.0}) {
      q.Query(Eigen::VectorXd::Constant(1, t), mean, cov);
      // E[y | x=t] = mu_y + s_xy / s_xx (t - mu_x);  Var = s_yy - s_xy^2 / s_xx
      EXPECT_NEAR(mean(0), 2.0 + 0.6 / 2.0 * (t - 1.0), 1e-14);
      EXPECT_NEAR(cov(0, 0), 1.0 - 0.36 / 2.0, 1e-14);
      EXPECT_DOUBLE_EQ(q.weights()(0), 1.0);
    }
  }
  // the other way round: x given y
  GmrQuery q{GaussianMixtureRegression(OneGaussian2D(), Split({1}))};
  Eigen::VectorXd mean(1);
  Eigen::MatrixXd cov(1, 1);
  q.Query(Eigen::VectorXd::Constant(1, 3.0), mean, cov);
  EXPECT_NEAR(mean(0), 1.0 + 0.6 / 1.0 * (3.0 - 2.0), 1e-14);
  EXPECT_NEAR(cov(0, 0), 2.0 - 0.36 / 1.0, 1e-14);
}

TEST(Gmr, TwoComponentsMatchTheDirectEvaluation) {
  const GaussianMixture g = TwoComponents3D();
  GmrQuery total{GaussianMixtureRegression(g)};
  GmrQuery within{GaussianMixtureRegression(g, Split({0}, {}, GmrCovariance::kWithinComponent))};
  EXPECT_EQ(total.model().options().outputs, (std::vector<int>{1, 2}));
  Eigen::VectorXd mean(2), mean_w(2);
  Eigen::MatrixXd cov(2, 2), cov_w(2, 2);
  for (double t : {0.0, 0.2, 0.45, 0.5, 0.7, 1.0}) {
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, t);
    const Direct d = DirectGmr(g, {0}, {1, 2}, x);
    total.Query(x, mean, cov);
    within.Query(x, mean_w, cov_w);
    EXPECT_LT((total.weights() - d.h).cwiseAbs().maxCoeff(), 1e-12) << "t=" << t;
    EXPECT_LT((mean - d.mean).cwiseAbs().maxCoeff(), 1e-12) << "t=" << t;
    EXPECT_LT((mean_w - d.mean).cwiseAbs().maxCoeff(), 1e-12) << "t=" << t;
    EXPECT_LT((cov - d.total).cwiseAbs().maxCoeff(), 1e-12) << "t=" << t;
    EXPECT_LT((cov_w - d.within).cwiseAbs().maxCoeff(), 1e-12) << "t=" << t;
  }
}

TEST(Gmr, TotalCovarianceAddsTheSpreadOfTheComponentMeans) {
  // halfway between the two components both answer; their conditional means differ, so the
  // total covariance exceeds the average within-component covariance by a PSD term
  const GaussianMixture g = TwoComponents3D();
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.47);
  const Direct d = DirectGmr(g, {0}, {1, 2}, x);
  ASSERT_GT(d.h.minCoeff(), 0.05);
  GmrQuery q{GaussianMixtureRegression(g)};
  Eigen::VectorXd mean(2);
  Eigen::MatrixXd cov(2, 2);
  q.Query(x, mean, cov);
  // sum_k h_k S_k^c, each S_k^c being the conditional covariance of component k alone
  Eigen::MatrixXd average_within = Eigen::MatrixXd::Zero(2, 2);
  for (int k = 0; k < 2; ++k) {
    GaussianMixture one;
    one.weights = Eigen::VectorXd::Ones(1);
    one.means = g.means.row(k);
    one.covariances = {g.covariances[k]};
    average_within += d.h(k) * DirectGmr(one, {0}, {1, 2}, x).total;
  }
  const Eigen::MatrixXd between = cov - average_within;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(between);
  EXPECT_GT(eig.eigenvalues().maxCoeff(), 0.1);  // the means are far apart relative to S_k
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12);
  // and the within-component form h_k^2 is strictly smaller still
  GmrQuery w{GaussianMixtureRegression(g, Split({0}, {}, GmrCovariance::kWithinComponent))};
  Eigen::MatrixXd cov_w(2, 2);
  w.Query(x, mean, cov_w);
  EXPECT_LT(cov_w.trace(), average_within.trace());
}

TEST(Gmr, SeveralInputsAndAChosenOutput) {
  const GaussianMixture g = TwoComponents3D();
  GmrQuery q{GaussianMixtureRegression(g, Split({2, 0}, {1}))};
  Eigen::VectorXd mean(1);
  Eigen::MatrixXd cov(1, 1);
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(-1.0, 0.2), Eigen::Vector2d(0.5, 0.45), Eigen::Vector2d(2.0, 0.7)}) {
    const Direct d = DirectGmr(g, {2, 0}, {1}, x);
    q.Query(x, mean, cov);
    EXPECT_NEAR(mean(0), d.mean(0), 1e-12);
    EXPECT_NEAR(cov(0, 0), d.total(0, 0), 1e-12);
  }
}

TEST(Gmr, FarOutsideTheDataTheNearestComponentWins) {
  const GaussianMixture g = TwoComponents3D();
  GmrQuery q{GaussianMixtureRegression(g)};
  Eigen::VectorXd mean(2);
  Eigen::MatrixXd cov(2, 2);
  // every density underflows to 0 here: the direct formula would give 0/0
  for (double t : {-1e4, 1e4, 1e100}) {
    q.Query(Eigen::VectorXd::Constant(1, t), mean, cov);
    EXPECT_TRUE(mean.allFinite() && cov.allFinite()) << t;
    EXPECT_TRUE(q.weights().allFinite()) << t;
    EXPECT_DOUBLE_EQ(q.weights().sum(), 1.0);
  }
  // far to the left the larger log pi_k N(t | mu_k, s_k) wins outright; which one, by hand
  const double t = -50.0;
  const double q0 = std::log(0.3) - 0.5 * std::log(0.04) - 0.5 * (t - 0.2) * (t - 0.2) / 0.04;
  const double q1 = std::log(0.7) - 0.5 * std::log(0.02) - 0.5 * (t - 0.7) * (t - 0.7) / 0.02;
  const int winner = q0 > q1 ? 0 : 1;
  q.Query(Eigen::VectorXd::Constant(1, t), mean, cov);
  EXPECT_DOUBLE_EQ(q.weights()(winner), 1.0);
  // the winner's own conditional: its regression line and its conditional covariance
  GaussianMixture one;
  one.weights = Eigen::VectorXd::Ones(1);
  one.means = g.means.row(winner);
  one.covariances = {g.covariances[winner]};
  const Direct d = DirectGmr(one, {0}, {1, 2}, Eigen::VectorXd::Constant(1, t));
  EXPECT_LT((mean - d.mean).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((cov - d.total).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Gmr, ReproduceMatchesSingleQueries) {
  const GaussianMixture g = TwoComponents3D();
  const GaussianMixtureRegression gmr(g);
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(40, 0.0, 1.0);
  const GmrResult r = gmr.Reproduce(t);
  ASSERT_EQ(r.means.rows(), 40);
  ASSERT_EQ(r.means.cols(), 2);
  ASSERT_EQ(r.covariances.size(), 40u);
  ASSERT_EQ(r.weights.cols(), 2);
  for (int i = 0; i < 40; ++i) {
    const Direct d = DirectGmr(g, {0}, {1, 2}, t.segment(i, 1));
    EXPECT_LT((r.means.row(i).transpose() - d.mean).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((r.covariances[i] - d.total).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(r.weights.row(i).sum(), 1.0, 1e-15);
  }
  EXPECT_THROW(gmr.Reproduce(Eigen::MatrixXd::Zero(3, 2)), InputError);
}

TEST(Gmr, BadSplitsAndModelsAreInputErrors) {
  const GaussianMixture g = TwoComponents3D();
  EXPECT_THROW(GaussianMixtureRegression(g, Split({})), InputError);
  EXPECT_THROW(GaussianMixtureRegression(g, Split({3})), InputError);
  EXPECT_THROW(GaussianMixtureRegression(g, Split({0, 0})), InputError);
  EXPECT_THROW(GaussianMixtureRegression(g, Split({0}, {0})), InputError);
  EXPECT_THROW(GaussianMixtureRegression(g, Split({0}, {-1})), InputError);
  EXPECT_THROW(GaussianMixtureRegression(g, Split({0, 1, 2})), InputError);
  GaussianMixture bad = g;
  bad.covariances[1](0, 0) = -1.0;
  try {
    GaussianMixtureRegression gmr(bad);
    FAIL() << "a non-positive input variance must be rejected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("component 1"), std::string::npos) << e.what();
  }
  bad = g;
  bad.weights << 0.0, 0.0;
  EXPECT_THROW(GaussianMixtureRegression{bad}, InputError);
}

}  // namespace
}  // namespace hst::core
