#include "core/em.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>
#include <string>

#include "core/error.h"
#include "core/gaussian.h"

namespace hst::core {
namespace {

// N points from a mixture with the given means (rows) and isotropic spreads, in component order
Eigen::MatrixXd SampleMixture(const Eigen::MatrixXd& means, const Eigen::VectorXd& spread, int per_component,
                              std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  const int k = static_cast<int>(means.rows());
  const int d = static_cast<int>(means.cols());
  Eigen::MatrixXd x(k * per_component, d);
  for (int c = 0; c < k; ++c)
    for (int i = 0; i < per_component; ++i)
      for (int j = 0; j < d; ++j) x(c * per_component + i, j) = means(c, j) + spread(c) * g(rng);
  return x;
}

Eigen::MatrixXd ThreeClusters(std::uint64_t seed = 1) {
  Eigen::MatrixXd means(3, 2);
  means << 0.0, 0.0, 4.0, 0.0, 0.0, 4.0;
  return SampleMixture(means, Eigen::Vector3d(0.3, 0.5, 0.4), 100, seed);
}

// log sum_k w_k N(x | k) directly, in long double
double DirectLogLikelihood(const GaussianMixture& m, const Eigen::MatrixXd& x) {
  std::vector<GaussianDensity> dens(m.K());
  for (int k = 0; k < m.K(); ++k) dens[k].Set(m.means.row(k).transpose(), m.covariances[k]);
  long double total = 0.0L;
  for (int i = 0; i < x.rows(); ++i) {
    long double p = 0.0L;
    for (int k = 0; k < m.K(); ++k)
      p += m.weights(k) * std::exp(static_cast<long double>(dens[k].LogDensity(x.row(i).transpose())));
    total += std::log(p);
  }
  return static_cast<double>(total);
}

TEST(Em, OneGaussianRecoversTheSampleMeanAndTheMaximumLikelihoodCovariance) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  Eigen::MatrixXd x(250, 3);
  for (int i = 0; i < 250; ++i) {
    const double a = g(rng), b = g(rng), c = g(rng);
    x.row(i) << 1.0 + a, -2.0 + 0.5 * a + 0.3 * b, 0.2 * c + 0.1 * a;
  }
  const Eigen::RowVectorXd mean = x.colwise().mean();
  const Eigen::MatrixXd centred = x.rowwise() - mean;
  const Eigen::MatrixXd mle = centred.transpose() * centred / 250.0;  // biased: divided by N

  for (const double reg : {0.0, 1e-3}) {
    EmOptions o;
    o.reg = reg;
    const EmResult r = FitGaussianMixture(x, o);
    EXPECT_LT((r.model.means.row(0) - mean).norm(), 1e-12);
    const Eigen::MatrixXd expected = mle + reg * Eigen::MatrixXd::Identity(3, 3);
    EXPECT_LT((r.model.covariances[0] - expected).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_DOUBLE_EQ(r.model.weights(0), 1.0);
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(r.loglik, DirectLogLikelihood(r.model, x), 1e-9);
  }
}

TEST(Em, LogLikelihoodMatchesADirectEvaluation) {
  const Eigen::MatrixXd x = ThreeClusters();
  GaussianMixture m;
  m.weights = Eigen::Vector3d(0.2, 0.5, 0.3);
  m.means = (Eigen::MatrixXd(3, 2) << 0.1, 0.0, 3.0, 1.0, -1.0, 3.0).finished();
  m.covariances = {(Eigen::MatrixXd(2, 2) << 1.0, 0.2, 0.2, 0.5).finished(), Eigen::MatrixXd::Identity(2, 2) * 2.0,
                   (Eigen::MatrixXd(2, 2) << 0.3, -0.1, -0.1, 0.4).finished()};
  const LogLikelihood ll = EvaluateLogLikelihood(m, x);
  const double direct = DirectLogLikelihood(m, x);
  EXPECT_NEAR(ll.total, direct, 1e-12 * std::abs(direct));
  EXPECT_EQ(ll.points, 300);
  EXPECT_DOUBLE_EQ(ll.mean, ll.total / 300);

  const Eigen::VectorXd per_point = PointLogLikelihoods(m, x);
  ASSERT_EQ(per_point.size(), 300);
  EXPECT_NEAR(per_point(17), DirectLogLikelihood(m, x.row(17)), 1e-12);
  EXPECT_NEAR(per_point.sum(), ll.total, 1e-9);

  const Eigen::MatrixXd resp = Responsibilities(m, x);
  ASSERT_EQ(resp.rows(), 300);
  ASSERT_EQ(resp.cols(), 3);
  EXPECT_LT((resp.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-14);
  // Bayes by hand for one point
  GaussianDensity g1;
  g1.Set(m.means.row(1).transpose(), m.covariances[1]);
  const Eigen::VectorXd x5 = x.row(5).transpose();
  EXPECT_NEAR(resp(5, 1), 0.5 * std::exp(g1.LogDensity(x5) - per_point(5)), 1e-13);
}

// scikit-learn 1.2.1, GaussianMixture(2, covariance_type='full', reg_covar=1e-6, tol=0,
// max_iter=10, weights_init, means_init, precisions_init=inv(covariances)) on this data
TEST(Em, AgreesWithScikitLearnFromTheSameStart) {
  Eigen::MatrixXd x(12, 2);
  x << 0.0, 0.1, 0.3, -0.2, 0.5, 0.4, -0.4, 0.2, 0.1, -0.5, 2.0, 2.1, 2.4, 1.7, 1.8, 2.5, 2.2, 2.2, 3.0, 1.0, 1.0, 1.2,
      2.6, 2.9;
  EmOptions o;
  o.components = 2;
  o.init = EmInit::kGiven;
  o.initial.weights = Eigen::Vector2d(0.5, 0.5);
  o.initial.means = (Eigen::MatrixXd(2, 2) << 0.5, 0.5, 1.5, 1.5).finished();
  o.initial.covariances = {Eigen::MatrixXd::Identity(2, 2), (Eigen::MatrixXd(2, 2) << 1.0, 0.3, 0.3, 0.8).finished()};
  o.tol = 0.0;
  o.max_iter = 10;
  const EmResult r = FitGaussianMixture(x, o);
  EXPECT_EQ(r.iterations, 10);
  EXPECT_FALSE(r.converged);

  const auto near = [](double ours, double sklearn) { EXPECT_NEAR(ours, sklearn, 1e-12 * std::abs(sklearn)); };
  near(r.model.weights(0), 0.5000373072742831);
  near(r.model.weights(1), 0.49996269272571686);
  near(r.model.means(0, 0), 0.25012845365877);
  near(r.model.means(0, 1), 0.20015408810755617);
  near(r.model.means(1, 0), 2.333360319079759);
  near(r.model.means(1, 1), 2.066651846446748);
  near(r.model.covariances[0](0, 0), 0.1893743657364005);
  near(r.model.covariances[0](0, 1), 0.15191729854006716);
  near(r.model.covariances[0](1, 1), 0.2836324906299485);
  near(r.model.covariances[1](0, 0), 0.15555873176444213);
  near(r.model.covariances[1](0, 1), -0.1288898212449895);
  near(r.model.covariances[1](1, 1), 0.36224622163103537);
  near(r.history.back(), -1.8528600379483409);  // scikit-learn's lower_bound_
  near(r.loglik_mean, -1.8528600379483413);     // scikit-learn's score(X)
}

TEST(Em, LogLikelihoodNeverDecreases) {
  const Eigen::MatrixXd x = ThreeClusters(5);
  for (const EmInit init : {EmInit::kKMeans, EmInit::kTimeBins}) {
    for (const int k : {2, 3, 5}) {
      EmOptions o;
      o.components = k;
      o.init = init;
      o.tol = 0.0;
      o.max_iter = 60;
      o.reg = 1e-9;  // a regularised M-step is not an exact maximiser; keep it negligible
      const EmResult r = FitGaussianMixture(x, o);
      ASSERT_EQ(static_cast<int>(r.history.size()), 60);
      for (std::size_t i = 1; i < r.history.size(); ++i)
        EXPECT_GE(r.history[i], r.history[i - 1] - 1e-12) << "K=" << k << " iteration " << i + 1;
      EXPECT_GE(r.loglik_mean, r.history.back() - 1e-12);
    }
  }
}

TEST(Em, RecoversAWellSeparatedMixture) {
  const Eigen::MatrixXd x = ThreeClusters(7);
  EmOptions o;
  o.components = 3;
  const EmResult r = FitGaussianMixture(x, o);
  EXPECT_TRUE(r.converged);
  const Eigen::MatrixXd truth = (Eigen::MatrixXd(3, 2) << 0.0, 0.0, 4.0, 0.0, 0.0, 4.0).finished();
  const Eigen::Vector3d spread(0.3, 0.5, 0.4);
  for (int t = 0; t < 3; ++t) {
    int k = 0;
    (r.model.means.rowwise() - truth.row(t)).rowwise().squaredNorm().minCoeff(&k);
    EXPECT_LT((r.model.means.row(k) - truth.row(t)).norm(), 0.15);
    EXPECT_NEAR(r.model.weights(k), 1.0 / 3.0, 1e-6);
    EXPECT_NEAR(std::sqrt(r.model.covariances[k].trace() / 2), spread(t), 0.08);
  }
}

TEST(Em, ToleranceZeroRunsExactlyMaxIterAndDefaultToleranceConverges) {
  const Eigen::MatrixXd x = ThreeClusters(9);
  EmOptions o;
  o.components = 3;
  o.tol = 0.0;
  o.max_iter = 37;
  EmResult r = FitGaussianMixture(x, o);
  EXPECT_EQ(r.iterations, 37);
  EXPECT_EQ(r.history.size(), 37u);
  EXPECT_FALSE(r.converged);

  o.tol = 1e-6;
  o.max_iter = 500;
  r = FitGaussianMixture(x, o);
  EXPECT_TRUE(r.converged);
  ASSERT_GE(r.history.size(), 2u);
  EXPECT_LT(std::abs(r.history.back() - r.history[r.history.size() - 2]), 1e-6);
  for (std::size_t i = 1; i + 1 < r.history.size(); ++i)
    EXPECT_GE(std::abs(r.history[i] - r.history[i - 1]), 1e-6) << "stopped late at " << i;
  EXPECT_GT(r.seconds, 0.0);
  EXPECT_FALSE(r.instruction_set.empty());
}

TEST(Em, ZeroIterationsReturnsTheStart) {
  const Eigen::MatrixXd x = ThreeClusters(2);
  EmOptions o;
  o.components = 2;
  o.init = EmInit::kGiven;
  o.initial.weights = Eigen::Vector2d(0.4, 0.6);
  o.initial.means = Eigen::MatrixXd::Zero(2, 2);
  o.initial.covariances = {Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2) * 3.0};
  o.max_iter = 0;
  const EmResult r = FitGaussianMixture(x, o);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.model.weights, o.initial.weights);
  EXPECT_NEAR(r.loglik, DirectLogLikelihood(o.initial, x), 1e-9);
}

TEST(Em, TheSameSeedGivesTheSameFit) {
  const Eigen::MatrixXd x = ThreeClusters(4);
  EmOptions o;
  o.components = 4;
  o.seed = 99;
  const EmResult a = FitGaussianMixture(x, o);
  const EmResult b = FitGaussianMixture(x, o);
  EXPECT_EQ(a.model.means, b.model.means);
  EXPECT_EQ(a.loglik, b.loglik);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(Em, TimeBinStartFollowsTheInputColumn) {
  // a line through time: each bin's mean sits at the middle of its third of the time range
  Eigen::MatrixXd x(90, 2);
  for (int i = 0; i < 90; ++i) x.row(i) << i, 2.0 * i;
  EmOptions o;
  o.components = 3;
  o.init = EmInit::kTimeBins;
  o.max_iter = 0;
  const EmResult r = FitGaussianMixture(x, o);
  EXPECT_NEAR(r.model.means(0, 0), 14.5, 1e-9);
  EXPECT_NEAR(r.model.means(1, 0), 44.5, 1e-9);
  EXPECT_NEAR(r.model.means(2, 1), 149.0, 1e-9);
  EXPECT_NEAR(r.model.weights(1), 1.0 / 3.0, 1e-12);
}

TEST(Em, LabelStartUsesTheGivenGroups) {
  const Eigen::MatrixXd x = ThreeClusters(6);
  Eigen::VectorXi labels(300);
  for (int i = 0; i < 300; ++i) labels(i) = i / 100;
  EmOptions o;
  o.components = 3;
  o.init = EmInit::kLabels;
  o.initial_labels = labels;
  o.max_iter = 0;
  const EmResult r = FitGaussianMixture(x, o);
  const GaussianMixture expected = MixtureFromLabels(x, labels, 3, o.reg, Eigen::MatrixXd());
  EXPECT_LT((r.model.means - expected.means).norm(), 1e-14);
  EXPECT_NEAR(r.model.means(1, 0), x.middleRows(100, 100).col(0).mean(), 1e-12);
  o.initial_labels(5) = 3;
  EXPECT_THROW(FitGaussianMixture(x, o), InputError);
  o.initial_labels = labels.head(10);
  EXPECT_THROW(FitGaussianMixture(x, o), InputError);
}

// ---- degenerate data: never NaN, a regularised answer, a restart, or a clear error ----

TEST(EmDegenerate, AConstantChannelIsRegularised) {
  Eigen::MatrixXd x = ThreeClusters(3);
  x.conservativeResize(Eigen::NoChange, 3);
  x.col(2).setConstant(0.25);
  EmOptions o;
  o.components = 3;
  const EmResult r = FitGaussianMixture(x, o);
  EXPECT_TRUE(std::isfinite(r.loglik));
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(r.model.covariances[k].allFinite());
    EXPECT_NEAR(r.model.covariances[k](2, 2), o.reg, 1e-12) << "the constant channel's variance is reg";
    EXPECT_NEAR(r.model.means(k, 2), 0.25, 1e-12);
  }
}

TEST(EmDegenerate, AConstantChannelWithoutRegularisationIsAClearError) {
  Eigen::MatrixXd x = ThreeClusters(3);
  x.conservativeResize(Eigen::NoChange, 3);
  x.col(2).setConstant(0.25);
  EmOptions o;
  o.components = 2;
  o.reg = 0.0;
  try {
    FitGaussianMixture(x, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("column 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("reg"), std::string::npos) << e.what();
  }
}

TEST(EmDegenerate, DuplicatePointsStayFinite) {
  const Eigen::MatrixXd same = Eigen::MatrixXd::Constant(20, 3, 1.5);
  for (const int k : {1, 2, 4}) {
    EmOptions o;
    o.components = k;
    const EmResult r = FitGaussianMixture(same, o);
    EXPECT_TRUE(std::isfinite(r.loglik)) << "K=" << k;
    EXPECT_TRUE(r.model.means.allFinite());
    EXPECT_NEAR(r.model.weights.sum(), 1.0, 1e-12);
    // every component that holds data sits on the point with covariance reg I; the empty ones
    // keep a negligible weight (and, as in scikit-learn, drift: their mean is 0/(0 + 10 eps))
    for (int c = 0; c < k; ++c) {
      EXPECT_TRUE(r.model.covariances[c].allFinite());
      if (r.model.weights(c) < 1e-9) continue;
      EXPECT_LT((r.model.means.row(c).array() - 1.5).abs().maxCoeff(), 1e-12);
      EXPECT_LT((r.model.covariances[c] - 1e-6 * Eigen::MatrixXd::Identity(3, 3)).norm(), 1e-12);
    }
    if (k > 1) {
      EXPECT_FALSE(r.warnings.empty()) << "the user hears about the empty clusters";
    }
  }
  // two distinct points, three components
  Eigen::MatrixXd two(10, 2);
  for (int i = 0; i < 10; ++i) two.row(i) << (i % 2), 0.5 * (i % 2);
  EmOptions o;
  o.components = 3;
  const EmResult r = FitGaussianMixture(two, o);
  EXPECT_TRUE(std::isfinite(r.loglik));
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(r.model.covariances[c].allFinite());
}

TEST(EmDegenerate, FewerPointsThanComponentsIsAClearError) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(3, 2);
  EmOptions o;
  o.components = 4;
  try {
    FitGaussianMixture(x, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3 data points cannot support 4 components"), std::string::npos) << e.what();
  }
}

TEST(EmDegenerate, ACollapsingComponentIsRestartedNotNaN) {
  // without reg, a component that owns a single far point collapses onto it
  Eigen::MatrixXd x = ThreeClusters(8);
  x.conservativeResize(x.rows() + 1, Eigen::NoChange);
  x.row(x.rows() - 1) << 40.0, 40.0;
  EmOptions o;
  o.components = 4;
  o.reg = 0.0;
  o.init = EmInit::kGiven;
  o.initial.weights = Eigen::Vector4d::Constant(0.25);
  o.initial.means = (Eigen::MatrixXd(4, 2) << 0.0, 0.0, 4.0, 0.0, 0.0, 4.0, 40.0, 40.0).finished();
  o.initial.covariances.assign(4, Eigen::MatrixXd::Identity(2, 2) * 0.2);
  const EmResult r = FitGaussianMixture(x, o);
  EXPECT_GE(r.reseeds, 1);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("collapsed"), std::string::npos) << r.warnings[0];
  EXPECT_TRUE(std::isfinite(r.loglik));
  for (int c = 0; c < 4; ++c) {
    EXPECT_TRUE(r.model.covariances[c].allFinite());
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r.model.covariances[c]).eigenvalues();
    EXPECT_GT(eig.minCoeff(), 1e-13 * eig.maxCoeff()) << "component " << c << " is not safely positive-definite";
  }
}

TEST(EmBadInput, NonFiniteDataNamesTheRowAndColumn) {
  Eigen::MatrixXd x = ThreeClusters();
  x(41, 1) = std::nan("");
  try {
    FitGaussianMixture(x, EmOptions{});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("row 42, column 2"), std::string::npos) << e.what();
  }
  x(41, 1) = 1e200;
  EXPECT_THROW(FitGaussianMixture(x, EmOptions{}), InputError);
  EXPECT_THROW(FitGaussianMixture(Eigen::MatrixXd(0, 2), EmOptions{}), InputError);
}

TEST(EmBadInput, OptionsOutOfRange) {
  const Eigen::MatrixXd x = ThreeClusters();
  EmOptions o;
  o.components = 0;
  EXPECT_THROW(FitGaussianMixture(x, o), InputError);
  o = EmOptions{};
  o.reg = -1.0;
  EXPECT_THROW(FitGaussianMixture(x, o), InputError);
  o = EmOptions{};
  o.tol = -1e-3;
  EXPECT_THROW(FitGaussianMixture(x, o), InputError);
  o = EmOptions{};
  o.max_iter = -1;
  EXPECT_THROW(FitGaussianMixture(x, o), InputError);
}

TEST(EmBadInput, AGivenStartIsChecked) {
  const Eigen::MatrixXd x = ThreeClusters();
  const auto message = [&](const GaussianMixture& start, int k) {
    EmOptions o;
    o.components = k;
    o.init = EmInit::kGiven;
    o.initial = start;
    try {
      FitGaussianMixture(x, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  GaussianMixture good;
  good.weights = Eigen::Vector2d(0.5, 0.5);
  good.means = Eigen::MatrixXd::Zero(2, 2);
  good.covariances.assign(2, Eigen::MatrixXd::Identity(2, 2));
  EXPECT_EQ(message(good, 2), "no error");
  EXPECT_NE(message(good, 3).find("2 components, 3 were asked for"), std::string::npos);

  GaussianMixture bad = good;
  bad.weights = Eigen::Vector2d(0.5, 0.6);
  EXPECT_NE(message(bad, 2).find("sum to"), std::string::npos);
  bad = good;
  bad.means = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_NE(message(bad, 2).find("means are 2 x 3, expected 2 x 2"), std::string::npos);
  bad = good;
  bad.covariances[1] << 1.0, 2.0, 2.0, 1.0;
  EXPECT_NE(message(bad, 2).find("covariance 2 is not positive-definite"), std::string::npos);
  bad = good;
  bad.covariances[0] << 1.0, 0.5, 0.0, 1.0;
  EXPECT_NE(message(bad, 2).find("covariance 1 is not symmetric"), std::string::npos);
  bad = good;
  bad.covariances.pop_back();
  EXPECT_NE(message(bad, 2).find("1 covariances for 2 weights"), std::string::npos);
}

TEST(MixtureFromLabels, BuildsCountsMeansAndRegularisedCovariances) {
  Eigen::MatrixXd x(5, 1);
  x << 0.0, 2.0, 10.0, 11.0, 12.0;
  const Eigen::VectorXi labels = (Eigen::VectorXi(5) << 0, 0, 1, 1, 1).finished();
  const GaussianMixture m = MixtureFromLabels(x, labels, 2, 0.5, Eigen::MatrixXd());
  EXPECT_NEAR(m.weights(0), 0.4, 1e-14);
  EXPECT_NEAR(m.means(0, 0), 1.0, 1e-14);
  EXPECT_NEAR(m.means(1, 0), 11.0, 1e-14);
  EXPECT_NEAR(m.covariances[0](0, 0), 1.0 + 0.5, 1e-14);
  EXPECT_NEAR(m.covariances[1](0, 0), 2.0 / 3.0 + 0.5, 1e-14);
}

}  // namespace
}  // namespace hst::core
