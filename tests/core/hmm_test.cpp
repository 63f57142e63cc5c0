#include "core/hmm.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <numbers>
#include <random>

namespace hst::core {
namespace {

// the 2-state, 1-D model of the hand-worked example
HiddenMarkovModel TwoStateExample() {
  HiddenMarkovModel h;
  h.states.weights = Eigen::Vector2d(0.5, 0.5);
  h.states.means = Eigen::Vector2d(0.0, 3.0);
  h.states.covariances = {Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1)};
  h.transition.resize(2, 2);
  h.transition << 0.7, 0.3,  //
      0.4, 0.6;
  h.initial = Eigen::Vector2d(0.6, 0.4);
  return h;
}

double LogGauss(const Eigen::VectorXd& x, const Eigen::VectorXd& mu, const Eigen::MatrixXd& S) {
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  const Eigen::VectorXd z = llt.matrixL().solve(x - mu);
  return -0.5 * (x.size() * std::log(2.0 * std::numbers::pi) +
                 2.0 * Eigen::MatrixXd(llt.matrixL()).diagonal().array().log().sum() + z.squaredNorm());
}

// the forward recursion entirely in the log domain (log-sum-exp), as an independent reference
double LogDomainLogLikelihood(const HiddenMarkovModel& h, const Eigen::MatrixXd& seq) {
  const int K = h.K();
  Eigen::VectorXd la(K);
  for (int k = 0; k < K; ++k)
    la(k) = std::log(h.initial(k)) +
            LogGauss(seq.row(0).transpose(), h.states.means.row(k).transpose(), h.states.covariances[k]);
  for (int t = 1; t < seq.rows(); ++t) {
    Eigen::VectorXd next(K);
    for (int j = 0; j < K; ++j) {
      double m = -INFINITY;
      for (int i = 0; i < K; ++i) m = std::max(m, la(i) + std::log(h.transition(i, j)));
      double s = 0.0;
      if (std::isfinite(m))
        for (int i = 0; i < K; ++i) s += std::exp(la(i) + std::log(h.transition(i, j)) - m);
      next(j) = (std::isfinite(m) ? m + std::log(s) : -INFINITY) +
                LogGauss(seq.row(t).transpose(), h.states.means.row(j).transpose(), h.states.covariances[j]);
    }
    la = next;
  }
  const double m = la.maxCoeff();
  return m + std::log((la.array() - m).exp().sum());
}

TEST(HmmForward, HandComputedTwoStateExample) {
  // x = 0, 3, 1;  N(0|0,1) = 0.398942, N(0|3,1) = 0.004432, N(1|0,1) = 0.241971, N(1|3,1) = 0.053991
  // alpha_1 = (0.6 * 0.398942, 0.4 * 0.004432)                                = (0.239365, 0.00177274)
  // alpha_2 = ((0.7 a1 + 0.4 a2) 0.004432, (0.3 a1 + 0.6 a2) 0.398942)        = (0.000745724, 0.0290722)
  // alpha_3 = ((0.7 a1 + 0.4 a2) 0.241971, (0.3 a1 + 0.6 a2) 0.0539910)       = (0.00294016, 0.000953861)
  // p(x) = 0.00389402, log p(x) = -5.548313
  const HmmForward f = Forward(TwoStateExample(), Eigen::Vector3d(0.0, 3.0, 1.0));
  ASSERT_EQ(f.alpha.rows(), 3);
  ASSERT_EQ(f.alpha.cols(), 2);
  const double raw[3][2] = {{0.239365, 0.00177274}, {0.000745724, 0.0290722}, {0.00294016, 0.000953861}};
  for (int t = 0; t < 3; ++t) {
    const double sum = raw[t][0] + raw[t][1];
    EXPECT_NEAR(f.alpha(t, 0), raw[t][0] / sum, 2e-6) << t;
    EXPECT_NEAR(f.alpha(t, 1), raw[t][1] / sum, 2e-6) << t;
  }
  EXPECT_NEAR(f.log_scale(0), std::log(0.239365 + 0.00177274), 1e-5);
  EXPECT_NEAR(f.loglik, -5.548313, 1e-6);
  EXPECT_NEAR(f.log_scale.sum(), f.loglik, 1e-12);
}

TEST(HmmForward, LogLikelihoodEqualsTheSumOverAllStatePaths) {
  const HiddenMarkovModel h = TwoStateExample();
  const Eigen::VectorXd x = (Eigen::VectorXd(6) << 0.2, 2.5, 1.4, -0.3, 3.3, 1.0).finished();
  double total = 0.0;
  for (int path = 0; path < 64; ++path) {
    double p = 1.0;
    for (int t = 0; t < 6; ++t) {
      const int s = (path >> t) & 1;
      const int prev = t > 0 ? (path >> (t - 1)) & 1 : -1;
      p *= (t == 0 ? h.initial(s) : h.transition(prev, s)) *
           std::exp(-0.5 * std::pow(x(t) - h.states.means(s, 0), 2)) / std::sqrt(2.0 * std::numbers::pi);
    }
    total += p;
  }
  EXPECT_NEAR(Forward(h, x).loglik, std::log(total), 1e-12);
  EXPECT_NEAR(LogLikelihood(h, {x, x}), 2.0 * std::log(total), 1e-12);
}

// a 3-state left-right model in 2-D with well separated states
HiddenMarkovModel LeftRightTruth() {
  HiddenMarkovModel h;
  h.states.weights = Eigen::Vector3d::Constant(1.0 / 3);
  h.states.means.resize(3, 2);
  h.states.means << 0.0, 0.0,  //
      1.0, 2.0,                //
      3.0, 1.0;
  Eigen::Matrix2d S0, S1, S2;
  S0 << 0.05, 0.01, 0.01, 0.04;
  S1 << 0.03, -0.01, -0.01, 0.06;
  S2 << 0.04, 0.0, 0.0, 0.02;
  h.states.covariances = {S0, S1, S2};
  h.transition.resize(3, 3);
  h.transition << 0.98, 0.02, 0.0,  //
      0.0, 0.97, 0.03,              //
      0.0, 0.0, 1.0;
  h.initial = Eigen::Vector3d(1.0, 0.0, 0.0);
  return h;
}

std::vector<Eigen::MatrixXd> Sample(const HiddenMarkovModel& h, int count, int T, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g;
  auto draw = [&](const Eigen::VectorXd& p) {
    double r = u(rng), acc = 0.0;
    for (int k = 0; k < p.size(); ++k)
      if ((acc += p(k)) >= r) return k;
    return static_cast<int>(p.size()) - 1;
  };
  std::vector<Eigen::MatrixXd> out;
  for (int m = 0; m < count; ++m) {
    Eigen::MatrixXd s(T, h.D());
    int state = draw(h.initial);
    for (int t = 0; t < T; ++t) {
      if (t > 0) state = draw(h.transition.row(state).transpose());
      const Eigen::MatrixXd L = h.states.covariances[state].llt().matrixL();
      Eigen::VectorXd z(h.D());
      for (int d = 0; d < h.D(); ++d) z(d) = g(rng);
      s.row(t) = (h.states.means.row(state).transpose() + L * z).transpose();
    }
    out.push_back(s);
  }
  return out;
}

TEST(HmmForward, LongSequencesDoNotUnderflow) {
  const HiddenMarkovModel h = LeftRightTruth();
  const Eigen::MatrixXd seq = Sample(h, 1, 3000, 3).front();
  const HmmForward f = Forward(h, seq);
  ASSERT_TRUE(std::isfinite(f.loglik));
  EXPECT_NEAR(f.loglik, LogDomainLogLikelihood(h, seq), 1e-8 * std::abs(f.loglik));
  EXPECT_LT((f.alpha.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-12);
}

TEST(HmmForward, AStepWhoseReachableStatesAreAllImplausibleIsRescaled) {
  // the first sample sits on state 1, but a left-right model must start in state 0, whose density
  // there is e^-5000 of state 1's: the shifted emissions of the reachable state underflow to 0
  HiddenMarkovModel h;
  h.states.weights = Eigen::Vector2d(0.5, 0.5);
  h.states.means = Eigen::Vector2d(0.0, 1.0);
  h.states.covariances = {Eigen::MatrixXd::Constant(1, 1, 1e-4), Eigen::MatrixXd::Ones(1, 1)};
  h.transition.resize(2, 2);
  h.transition << 0.9, 0.1,  //
      0.0, 1.0;
  h.initial = Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector4d x(1.0, 1.1, 0.9, 1.0);
  const HmmForward f = Forward(h, x);
  ASSERT_TRUE(std::isfinite(f.loglik));
  EXPECT_NEAR(f.loglik, LogDomainLogLikelihood(h, x), 1e-9 * std::abs(f.loglik));
  EXPECT_DOUBLE_EQ(f.alpha(0, 0), 1.0);  // only state 0 is reachable at first
  EXPECT_GT(f.alpha(1, 1), 0.999);       // then the data pulls it to state 1 at once
}

TEST(HmmKBins, EqualTimeBinsGiveTheStartingStates) {
  Eigen::MatrixXd s(6, 1);
  s << 0, 0, 1, 1, 2, 2;
  HmmOptions o;
  o.states = 3;
  o.reg = 1e-3;
  const HiddenMarkovModel h = InitHmmKBins({s, s}, o);
  EXPECT_TRUE(h.states.means.isApprox(Eigen::Vector3d(0, 1, 2)));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(h.states.covariances[k](0, 0), 1e-3, 1e-15);
  // bins of 2 samples: stay with 1 - 1/2, move on with 1/2, the last state absorbs
  Eigen::Matrix3d expected;
  expected << 0.5, 0.5, 0, 0, 0.5, 0.5, 0, 0, 1;
  EXPECT_TRUE(h.transition.isApprox(expected)) << h.transition;
  EXPECT_EQ(h.initial, Eigen::Vector3d(1, 0, 0));
  ValidateHmm(h);

  o.topology = HmmTopology::kErgodic;
  const HiddenMarkovModel e = InitHmmKBins({s}, o);
  EXPECT_TRUE((e.transition.array() > 0.0).all());
  EXPECT_NEAR(e.transition(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(e.transition(0, 2), 0.25, 1e-15);
  EXPECT_TRUE(e.initial.isApprox(Eigen::Vector3d::Constant(1.0 / 3)));

  o.topology = HmmTopology::kLeftRight;
  o.max_jump = 2;
  const HiddenMarkovModel skip = InitHmmKBins({s}, o);
  EXPECT_NEAR(skip.transition(0, 1), 0.25, 1e-15);
  EXPECT_NEAR(skip.transition(0, 2), 0.25, 1e-15);
  EXPECT_NEAR(skip.transition(1, 2), 0.5, 1e-15);
}

TEST(BaumWelch, NeverDecreasesTheLikelihoodAndKeepsTheStructure) {
  const std::vector<Eigen::MatrixXd> data = Sample(LeftRightTruth(), 4, 400, 11);
  HmmOptions o;
  o.states = 4;  // one more than the truth: the extra state must still obey the topology
  o.max_jump = 1;
  o.reg = 1e-10;
  o.tol = 0.0;
  o.max_iter = 25;
  int calls = 0;
  o.progress = [&](int iteration, double loglik) {
    ++calls;
    EXPECT_EQ(iteration, calls);
    EXPECT_TRUE(std::isfinite(loglik));
  };
  const HmmFit fit = FitHmm(data, o);
  EXPECT_EQ(fit.iterations, 25);  // tol 0 runs exactly max_iter
  EXPECT_FALSE(fit.converged);
  EXPECT_EQ(calls, 25);
  ASSERT_EQ(fit.history.size(), 26u);
  for (size_t i = 1; i < fit.history.size(); ++i)
    EXPECT_GE(fit.history[i], fit.history[i - 1] - 1e-9 * std::abs(fit.history[i - 1])) << "iteration " << i;
  EXPECT_GT(fit.history.back(), fit.history.front());
  EXPECT_DOUBLE_EQ(fit.loglik, fit.history.back());
  EXPECT_NEAR(fit.loglik, LogLikelihood(fit.model, data), 1e-9 * std::abs(fit.loglik));
  const Eigen::MatrixXd& A = fit.model.transition;
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(A.row(i).sum(), 1.0, 1e-12) << "row " << i;
    for (int j = 0; j < 4; ++j)
      if (j < i || j > i + 1) {
        EXPECT_EQ(A(i, j), 0.0) << i << "," << j;  // exactly zero
      }
  }
  EXPECT_EQ(fit.model.initial, Eigen::Vector4d(1, 0, 0, 0));
  EXPECT_NEAR(fit.model.states.weights.sum(), 1.0, 1e-12);
  ValidateHmm(fit.model);
}

TEST(BaumWelch, RecoversALeftRightModel) {
  const HiddenMarkovModel truth = LeftRightTruth();
  const std::vector<Eigen::MatrixXd> data = Sample(truth, 4, 300, 5);
  HmmOptions o;
  o.states = 3;
  const HmmFit fit = FitHmm(data, o);
  EXPECT_TRUE(fit.converged);
  EXPECT_LT(fit.iterations, 100);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT((fit.model.states.means.row(k) - truth.states.means.row(k)).norm(), 0.05) << k;
    EXPECT_LT((fit.model.states.covariances[k] - truth.states.covariances[k]).cwiseAbs().maxCoeff(), 0.015) << k;
  }
  // stays of ~50 and ~33 samples: a_00 = 0.98, a_11 = 0.97 (within sampling error of 4 demos)
  EXPECT_NEAR(fit.model.transition(0, 0), 0.98, 0.01);
  EXPECT_NEAR(fit.model.transition(1, 1), 0.97, 0.015);
  EXPECT_DOUBLE_EQ(fit.model.transition(2, 2), 1.0);
  EXPECT_GT(fit.loglik, LogLikelihood(InitHmmKBins(data, o), data));
}

TEST(BaumWelch, ErgodicModelLearnsItsTransitions) {
  HiddenMarkovModel truth;
  truth.states.weights = Eigen::Vector2d(0.5, 0.5);
  truth.states.means = Eigen::Vector2d(-1.0, 1.0);
  truth.states.covariances = {Eigen::MatrixXd::Constant(1, 1, 0.04), Eigen::MatrixXd::Constant(1, 1, 0.04)};
  truth.transition.resize(2, 2);
  truth.transition << 0.9, 0.1,  //
      0.2, 0.8;
  truth.initial = Eigen::Vector2d(0.5, 0.5);
  const std::vector<Eigen::MatrixXd> data = Sample(truth, 4, 3000, 9);
  HmmOptions o;
  o.states = 2;
  o.topology = HmmTopology::kErgodic;
  const HmmFit fit = FitHmm(data, o);
  // k-bins may order the states either way
  const int lo = fit.model.states.means(0, 0) < fit.model.states.means(1, 0) ? 0 : 1;
  const int hi = 1 - lo;
  EXPECT_NEAR(fit.model.states.means(lo, 0), -1.0, 0.02);
  EXPECT_NEAR(fit.model.states.means(hi, 0), 1.0, 0.02);
  EXPECT_NEAR(fit.model.transition(lo, hi), 0.1, 0.015);
  EXPECT_NEAR(fit.model.transition(hi, lo), 0.2, 0.02);
}

TEST(BaumWelch, DuplicatingTheDataChangesNothing) {
  const std::vector<Eigen::MatrixXd> data = Sample(LeftRightTruth(), 1, 200, 2);
  HmmOptions o;
  o.states = 3;
  o.tol = 0.0;
  o.max_iter = 5;
  const HmmFit once = FitHmm(data, o);
  const HmmFit twice = FitHmm({data[0], data[0]}, o);
  EXPECT_LT((once.model.transition - twice.model.transition).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((once.model.states.means - twice.model.states.means).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(twice.loglik, 2.0 * once.loglik, 1e-9 * std::abs(once.loglik));
}

TEST(Hmm, BadInputIsAnInputError) {
  HmmOptions o;
  o.states = 3;
  EXPECT_THROW(InitHmmKBins({}, o), InputError);
  EXPECT_THROW(InitHmmKBins({Eigen::MatrixXd::Zero(2, 1)}, o), InputError);  // fewer samples than states
  EXPECT_THROW(InitHmmKBins({Eigen::MatrixXd::Random(9, 2), Eigen::MatrixXd::Random(9, 3)}, o), InputError);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Random(9, 2);
  nan(4, 1) = std::nan("");
  EXPECT_THROW(InitHmmKBins({nan}, o), InputError);

  HiddenMarkovModel h = TwoStateExample();
  h.transition(0, 0) = 0.5;  // row sums to 0.8
  EXPECT_THROW(ValidateHmm(h), InputError);
  h = TwoStateExample();
  h.initial = Eigen::Vector3d(0.2, 0.3, 0.5);
  EXPECT_THROW(ValidateHmm(h), InputError);
  h = TwoStateExample();
  h.states.covariances[1](0, 0) = -1.0;
  try {
    ValidateHmm(h);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("state 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Forward(TwoStateExample(), Eigen::MatrixXd::Zero(4, 2)), InputError);
}

}  // namespace
}  // namespace hst::core
