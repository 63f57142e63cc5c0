#include "core/gmra.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <numbers>
#include <random>

namespace hst::core {
namespace {

GaussianMixture ThreeComponents() {
  GaussianMixture g;
  g.weights = Eigen::Vector3d(0.2, 0.5, 0.3);
  g.means.resize(3, 3);
  g.means << 0.0, 1.0, 0.0,  //
      1.0, -1.0, 0.5,        //
      2.0, 0.5, 2.0;
  for (int k = 0; k < 3; ++k) {
    Eigen::Matrix3d S;
    S << 0.3, 0.1 * (k - 1), 0.05,  //
        0.1 * (k - 1), 0.2, 0.0,    //
        0.05, 0.0, 0.1 + 0.05 * k;
    g.covariances.push_back(S);
  }
  return g;
}

TEST(Gmra, AnHmmThatForgetsItsPastIsPlainGmr) {
  // every row of the transition matrix and the initial vector equal the GMM priors: then
  // alpha_t(k) is proportional to pi_k N(x_t | mu_k^I, S_k^I), GMR's responsibility
  const GaussianMixture g = ThreeComponents();
  HiddenMarkovModel h;
  h.states = g;
  h.transition = g.weights.transpose().replicate(3, 1);
  h.initial = g.weights;
  GmrOptions o;
  o.inputs = {0};
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(30, -0.5, 2.5);
  const GmrResult a = Gmra(h, x, o);
  const GmrResult r = GaussianMixtureRegression(g, o).Reproduce(x);
  EXPECT_LT((a.weights - r.weights).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.means - r.means).cwiseAbs().maxCoeff(), 1e-12);
  for (int t = 0; t < 30; ++t) EXPECT_LT((a.covariances[t] - r.covariances[t]).cwiseAbs().maxCoeff(), 1e-12) << t;
}

TEST(Gmra, TheForwardVariableSeparatesStatesTheInputCannot) {
  // out and back over the same positions: both states have the same input marginal (x ~ 0.5),
  // forces +1 on the way out and -1 on the way back. GMR can only average them (0); a left-right
  // GMRa follows the chain: alpha_t(0) = a^t with a = a_00, so the force is 2 a^t - 1 and its
  // total variance 0.01 + 1 - mean^2
  HiddenMarkovModel h;
  h.states.weights = Eigen::Vector2d(0.5, 0.5);
  h.states.means.resize(2, 2);
  h.states.means << 0.5, 1.0,  //
      0.5, -1.0;
  h.states.covariances = {Eigen::Vector2d(0.1, 0.01).asDiagonal(), Eigen::Vector2d(0.1, 0.01).asDiagonal()};
  const double a = 0.9;
  h.transition.resize(2, 2);
  h.transition << a, 1.0 - a,  //
      0.0, 1.0;
  h.initial = Eigen::Vector2d(1.0, 0.0);
  GmrOptions o;
  o.inputs = {0};
  const int T = 40;
  Eigen::VectorXd x(T);
  for (int t = 0; t < T; ++t) x(t) = 0.5 + 0.4 * std::sin(std::numbers::pi * t / (T - 1));
  const GmrResult r = Gmra(h, x, o);
  for (int t = 0; t < T; ++t) {
    const double expected = 2.0 * std::pow(a, t) - 1.0;
    EXPECT_NEAR(r.means(t, 0), expected, 1e-12) << t;
    EXPECT_NEAR(r.covariances[t](0, 0), 0.01 + 1.0 - expected * expected, 1e-12) << t;
    EXPECT_NEAR(r.weights(t, 0), std::pow(a, t), 1e-12) << t;
  }
  // GMR of the same states: the average, whatever the input
  const GmrResult plain = GaussianMixtureRegression(h.states, o).Reproduce(x);
  EXPECT_LT(plain.means.cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Gmra, MatchesAHandRolledRecursion) {
  // a left-right chain over ThreeComponents with inputs (x0, x2) and output x1
  HiddenMarkovModel h;
  h.states = ThreeComponents();
  h.transition.resize(3, 3);
  h.transition << 0.8, 0.2, 0.0,  //
      0.0, 0.7, 0.3,              //
      0.0, 0.0, 1.0;
  h.initial = Eigen::Vector3d(1.0, 0.0, 0.0);
  GmrOptions o;
  o.inputs = {0, 2};
  o.outputs = {1};
  o.covariance = GmrCovariance::kWithinComponent;
  const int T = 12;
  Eigen::MatrixXd in(T, 2);
  for (int t = 0; t < T; ++t) in.row(t) << 2.0 * t / (T - 1), 2.0 * t / (T - 1) + 0.1 * std::sin(t);
  const GmrResult r = Gmra(h, in, o);

  Eigen::VectorXd alpha(3);
  for (int t = 0; t < T; ++t) {
    const Eigen::Vector2d xi = in.row(t).transpose();
    Eigen::VectorXd pred = t == 0 ? h.initial : Eigen::VectorXd(h.transition.transpose() * alpha);
    Eigen::VectorXd m(3), s(3);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix3d& S = h.states.covariances[k];
      Eigen::Matrix2d Sii;
      Sii << S(0, 0), S(0, 2), S(2, 0), S(2, 2);
      const Eigen::RowVector2d Soi(S(1, 0), S(1, 2));
      const Eigen::Vector2d d = xi - Eigen::Vector2d(h.states.means(k, 0), h.states.means(k, 2));
      pred(k) *= std::exp(-0.5 * d.dot(Sii.inverse() * d)) / (2.0 * std::numbers::pi * std::sqrt(Sii.determinant()));
      m(k) = h.states.means(k, 1) + Soi * Sii.inverse() * d;
      s(k) = S(1, 1) - Soi * Sii.inverse() * Soi.transpose();
    }
    alpha = pred / pred.sum();
    EXPECT_LT((r.weights.row(t).transpose() - alpha).cwiseAbs().maxCoeff(), 1e-12) << t;
    EXPECT_NEAR(r.means(t, 0), alpha.dot(m), 1e-12) << t;
    EXPECT_NEAR(r.covariances[t](0, 0), alpha.cwiseAbs2().dot(s), 1e-12) << t;
  }
}

TEST(Gmra, ReproducesAnImpulseFromALearntHmm) {
  // the thesis' use: an HMM trained on (angle, force) of warped demos, then the force profile
  // for a given angle trajectory. The force is a narrow pulse at angle 0.6
  auto force = [](double angle) { return std::exp(-std::pow((angle - 0.6) / 0.06, 2)); };
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::MatrixXd> demos;
  for (int m = 0; m < 4; ++m) {
    const int T = 280 + 15 * m;
    Eigen::MatrixXd d(T, 2);
    for (int t = 0; t < T; ++t) {
      const double angle = std::pow(static_cast<double>(t) / (T - 1), 0.8 + 0.12 * m);
      d.row(t) << angle + noise(rng), force(angle) + noise(rng);
    }
    demos.push_back(d);
  }
  HmmOptions ho;
  ho.states = 10;
  const HmmFit fit = FitHmm(demos, ho);
  GmrOptions o;
  o.inputs = {0};
  const Eigen::VectorXd angle = Eigen::VectorXd::LinSpaced(300, 0.0, 1.0);
  const GmrResult r = Gmra(fit.model, angle, o);
  Eigen::VectorXd truth(300);
  for (int t = 0; t < 300; ++t) truth(t) = force(angle(t));
  const double rms = std::sqrt((r.means.col(0) - truth).squaredNorm() / 300);
  const double spread = std::sqrt((truth.array() - truth.mean()).square().mean());
  EXPECT_LT(rms, 0.15 * spread) << "rms " << rms << " vs signal " << spread;  // measured 0.08
  // the peak is where it should be
  Eigen::Index peak = 0;
  r.means.col(0).maxCoeff(&peak);
  EXPECT_NEAR(angle(peak), 0.6, 0.05);
}

TEST(Gmra, BadInputIsAnInputError) {
  HiddenMarkovModel h;
  h.states = ThreeComponents();
  h.transition = Eigen::Matrix3d::Identity();
  h.initial = Eigen::Vector3d(1.0, 0.0, 0.0);
  GmrOptions o;
  o.inputs = {0};
  EXPECT_THROW(Gmra(h, Eigen::MatrixXd::Zero(5, 2), o), InputError);
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(4);
  nan(2) = std::nan("");
  EXPECT_THROW(Gmra(h, nan, o), InputError);
  o.inputs = {7};
  EXPECT_THROW(Gmra(h, Eigen::VectorXd::Zero(4), o), InputError);
  h.initial = Eigen::Vector3d(0.5, 0.0, 0.0);
  o.inputs = {0};
  EXPECT_THROW(Gmra(h, Eigen::VectorXd::Zero(4), o), InputError);
}

}  // namespace
}  // namespace hst::core
