// Numerical robustness of the learning core on awkward data (issue 8, part 6): data sets from
// 1e-6 to 1e6 in scale, duplicated points, collinear and near-singular data, constant channels,
// and more components than the data supports. Properties, over many seeded random cases:
//   - EM either returns a mixture with finite numbers, weights summing to 1 and symmetric
//     positive-definite covariances, or refuses with an InputError; never NaN
//   - EM's mean log-likelihood never decreases by more than rounding (when no component had to be
//     restarted)
//   - GMR's conditional covariances are symmetric positive semi-definite, also far from the data
//   - HMM transition rows and the initial vector stay distributions; Baum-Welch's log-likelihood
//     never decreases by more than rounding; the forward pass stays normalised
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/em.h"
#include "core/error.h"
#include "core/gmr.h"
#include "core/hmm.h"

namespace hst::core {
namespace {

// the shapes of awkward data the properties run over
enum class Shape { kBlobs, kDuplicated, kCollinear, kNearSingular, kConstantChannel, kFewDistinct };
const char* ShapeName(Shape s) {
  switch (s) {
    case Shape::kBlobs: return "blobs";
    case Shape::kDuplicated: return "duplicated";
    case Shape::kCollinear: return "collinear";
    case Shape::kNearSingular: return "near-singular";
    case Shape::kConstantChannel: return "constant-channel";
    case Shape::kFewDistinct: return "few-distinct";
  }
  return "?";
}
constexpr Shape kShapes[] = {Shape::kBlobs,        Shape::kDuplicated,      Shape::kCollinear,
                             Shape::kNearSingular, Shape::kConstantChannel, Shape::kFewDistinct};
constexpr double kScales[] = {1e-6, 1e-3, 1.0, 1e3, 1e6};

// N x D data of the given shape at the given scale; column 0 increases like a time input
Eigen::MatrixXd MakeData(Shape shape, int n, int dim, double scale, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(n, dim);
  for (int i = 0; i < n; ++i) {
    x(i, 0) = static_cast<double>(i) / (n - 1);
    const int blob = i * 3 / n;
    for (int d = 1; d < dim; ++d) x(i, d) = blob * (d % 2 ? 1.0 : -0.5) + 0.1 * normal(rng);
  }
  switch (shape) {
    case Shape::kBlobs: break;
    case Shape::kDuplicated:  // every point four times over
      for (int i = 0; i < n; ++i) x.row(i) = x.row(i - i % 4);
      break;
    case Shape::kCollinear: {  // every point on one line through the space
      std::uniform_real_distribution<double> u(-1.0, 1.0);  // own draws: no dependence on test order
      Eigen::RowVectorXd direction(dim);
      for (int d = 0; d < dim; ++d) direction(d) = u(rng);
      for (int i = 0; i < n; ++i) x.row(i) = x(i, 0) * direction;
      break;
    }
    case Shape::kNearSingular:  // the last channel a copy of the first plus 1e-9 noise
      for (int i = 0; i < n; ++i) x(i, dim - 1) = x(i, 0) + 1e-9 * normal(rng);
      break;
    case Shape::kConstantChannel: x.col(dim - 1).setConstant(0.25); break;
    case Shape::kFewDistinct:  // three distinct points only
      for (int i = 0; i < n; ++i) x.row(i) = x.row((i % 3) * (n / 3));
      break;
  }
  return x * scale;
}

// symmetric (relative to its size) with every eigenvalue above zero, and Cholesky succeeds
::testing::AssertionResult SymmetricPositiveDefinite(const Eigen::MatrixXd& s) {
  if (!s.allFinite()) return ::testing::AssertionFailure() << "not finite:\n" << s;
  const double size = s.cwiseAbs().maxCoeff();
  if ((s - s.transpose()).cwiseAbs().maxCoeff() > 1e-12 * size)
    return ::testing::AssertionFailure() << "not symmetric:\n" << s;
  if (Eigen::LLT<Eigen::MatrixXd>(s).info() != Eigen::Success)
    return ::testing::AssertionFailure() << "Cholesky fails:\n" << s;
  const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s).eigenvalues().minCoeff();
  if (!(smallest > 0)) return ::testing::AssertionFailure() << "smallest eigenvalue " << smallest << ":\n" << s;
  return ::testing::AssertionSuccess();
}

// symmetric with no eigenvalue below rounding; `scale` is the size of the terms it was computed
// from (a conditional covariance near zero carries their rounding, not its own)
::testing::AssertionResult SymmetricPositiveSemiDefinite(const Eigen::MatrixXd& s, double scale) {
  if (!s.allFinite()) return ::testing::AssertionFailure() << "not finite:\n" << s;
  const double size = std::max(s.cwiseAbs().maxCoeff(), scale);
  if ((s - s.transpose()).cwiseAbs().maxCoeff() > 1e-12 * size + 1e-300)
    return ::testing::AssertionFailure() << "not symmetric:\n" << s;
  const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s).eigenvalues().minCoeff();
  if (smallest < -1e-10 * size) return ::testing::AssertionFailure() << "eigenvalue " << smallest << ":\n" << s;
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult ValidMixture(const GaussianMixture& g, int dim) {
  if (g.D() != dim || g.means.rows() != g.K() || static_cast<int>(g.covariances.size()) != g.K())
    return ::testing::AssertionFailure() << "shapes";
  if (!g.weights.allFinite() || !g.means.allFinite()) return ::testing::AssertionFailure() << "non-finite";
  if ((g.weights.array() < 0).any() || std::abs(g.weights.sum() - 1.0) > 1e-9)
    return ::testing::AssertionFailure() << "weights " << g.weights.transpose();
  for (int k = 0; k < g.K(); ++k) {
    auto pd = SymmetricPositiveDefinite(g.covariances[k]);
    if (!pd) return pd << " (component " << k << ")";
  }
  return ::testing::AssertionSuccess();
}

// a drop of the mean log-likelihood beyond what rounding explains
::testing::AssertionResult NonDecreasing(const std::vector<double>& history) {
  for (std::size_t i = 1; i < history.size(); ++i) {
    const double slack = 1e-9 * std::max(1.0, std::abs(history[i - 1]));
    if (!std::isfinite(history[i]) || history[i] < history[i - 1] - slack)
      return ::testing::AssertionFailure() << "iteration " << i << ": " << history[i - 1] << " -> " << history[i];
  }
  return ::testing::AssertionSuccess();
}

struct Case {
  Shape shape;
  double scale;
  int n, dim, components;
  std::uint64_t seed;
  std::string Name() const {
    return std::string(ShapeName(shape)) + " scale " + std::to_string(scale) + " N " + std::to_string(n) + " D " +
           std::to_string(dim) + " K " + std::to_string(components) + " seed " + std::to_string(seed);
  }
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  std::uint64_t seed = 1;
  for (Shape shape : kShapes)
    for (double scale : kScales)
      for (int components : {1, 3, 8})
        for (int dim : {2, 4}) cases.push_back({shape, scale, 60, dim, components, seed++});
  return cases;
}

// the regularisation a user would pick for data of this scale (reg is absolute: 1e-6 of the
// data's variance, as for unit-scale data)
double RegFor(double scale) { return 1e-6 * scale * scale; }

TEST(NumericRobustness, EmNeverYieldsNanOrANonPositiveDefiniteCovariance) {
  int fitted = 0, refused = 0;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.Name());
    std::mt19937_64 rng(c.seed);
    const Eigen::MatrixXd x = MakeData(c.shape, c.n, c.dim, c.scale, rng);
    for (double reg : {RegFor(c.scale), 1e-6}) {
      EmOptions options;
      options.components = c.components;
      options.seed = c.seed;
      options.reg = reg;
      options.max_iter = 60;
      EmResult fit;
      try {
        fit = FitGaussianMixture(x, options);
      } catch (const InputError& e) {
        // a refusal is allowed only with a message saying what to change
        EXPECT_FALSE(std::string(e.what()).empty());
        ++refused;
        continue;
      }
      ++fitted;
      ASSERT_TRUE(ValidMixture(fit.model, c.dim)) << "reg " << reg;
      ASSERT_TRUE(std::isfinite(fit.loglik)) << "reg " << reg;
      // EM is monotone when reg is small against the data's variance; a reg that dominates it
      // (1e-6 on data of scale 1e-3) regularises the M-step and may cost likelihood
      if (fit.reseeds == 0 && reg == RegFor(c.scale)) {
        EXPECT_TRUE(NonDecreasing(fit.history)) << "reg " << reg;
      }
      // the fitted model scores its own data to a finite number
      ASSERT_TRUE(std::isfinite(EvaluateLogLikelihood(fit.model, x).total));
    }
  }
  // the data-scaled regularisation always fits; the properties above are not vacuous
  EXPECT_GE(fitted, static_cast<int>(Cases().size()));
  RecordProperty("em_fits", fitted);
  RecordProperty("em_refusals", refused);
}

TEST(NumericRobustness, EmWithMoreComponentsThanDistinctPointsStaysValid) {
  // 5 distinct points, each 6 times; K = 5..12 (more components than distinct points, up to K = N / 2.5)
  std::mt19937_64 rng(7);
  Eigen::MatrixXd distinct = Eigen::MatrixXd::Random(5, 3);
  Eigen::MatrixXd x(30, 3);
  for (int i = 0; i < 30; ++i) x.row(i) = distinct.row(i % 5);
  for (int components = 5; components <= 12; ++components) {
    SCOPED_TRACE(components);
    EmOptions options;
    options.components = components;
    options.max_iter = 50;
    try {
      const EmResult fit = FitGaussianMixture(x, options);
      ASSERT_TRUE(ValidMixture(fit.model, 3));
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("component"), std::string::npos) << e.what();
    }
  }
  // K equal to N: every point its own component is still a valid mixture or a clear refusal
  EmOptions options;
  options.components = 30;
  try {
    ASSERT_TRUE(ValidMixture(FitGaussianMixture(x, options).model, 3));
  } catch (const InputError& e) {
    EXPECT_FALSE(std::string(e.what()).empty());
  }
  // K above N is refused
  options.components = 31;
  EXPECT_THROW(FitGaussianMixture(x, options), InputError);
}

TEST(NumericRobustness, GmrCovariancesStayPositiveSemiDefiniteEverywhere) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.Name());
    std::mt19937_64 rng(c.seed);
    const Eigen::MatrixXd x = MakeData(c.shape, c.n, c.dim, c.scale, rng);
    EmOptions options;
    options.components = c.components;
    options.seed = c.seed;
    options.reg = RegFor(c.scale);
    options.max_iter = 40;
    GaussianMixture gmm;
    try {
      gmm = FitGaussianMixture(x, options).model;
    } catch (const InputError&) {
      continue;  // a refused fit is the EM test's business
    }
    for (GmrCovariance kind : {GmrCovariance::kTotal, GmrCovariance::kWithinComponent}) {
      GmrOptions gmr_options;
      gmr_options.covariance = kind;
      const GaussianMixtureRegression gmr(gmm, gmr_options);
      // inside the data, at its edges, and far outside it (one component takes over)
      Eigen::VectorXd t(9);
      t << -1e3, -1.0, 0.0, 0.1, 0.37, 0.5, 0.99, 1.0, 1e3;
      const GmrResult result = gmr.Reproduce(t * c.scale);
      ASSERT_TRUE(result.means.allFinite());
      for (int q = 0; q < t.size(); ++q) {
        double scale = 0.0;
        for (const Eigen::MatrixXd& c : gmm.covariances) scale = std::max(scale, c.cwiseAbs().maxCoeff());
        ASSERT_TRUE(SymmetricPositiveSemiDefinite(result.covariances[q], scale)) << "query " << t(q);
        ASSERT_NEAR(result.weights.row(q).sum(), 1.0, 1e-9);
      }
    }
  }
}

// sequences for an HMM: noisy copies of one path, with duplicated samples and flat stretches
std::vector<Eigen::MatrixXd> Sequences(int count, int length, int dim, double scale, bool flat, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  std::vector<Eigen::MatrixXd> sequences;
  for (int m = 0; m < count; ++m) {
    Eigen::MatrixXd s(length, dim);
    for (int t = 0; t < length; ++t) {
      const double phase = static_cast<double>(t) / (length - 1);
      for (int d = 0; d < dim; ++d) s(t, d) = std::sin(3.0 * phase + d) + 0.05 * normal(rng);
      // a flat stretch: the hand rests, every sample identical
      if (flat && t > length / 3 && t < length / 2) s.row(t) = s.row(length / 3);
    }
    sequences.push_back(s * scale);
  }
  return sequences;
}

::testing::AssertionResult Stochastic(const Eigen::MatrixXd& rows) {
  if (!rows.allFinite() || (rows.array() < 0).any()) return ::testing::AssertionFailure() << rows;
  for (int i = 0; i < rows.rows(); ++i)
    if (std::abs(rows.row(i).sum() - 1.0) > 1e-9) return ::testing::AssertionFailure() << "row " << i << ": " << rows.row(i);
  return ::testing::AssertionSuccess();
}

TEST(NumericRobustness, HmmRowsStayStochasticAndBaumWelchNeverLosesLikelihood) {
  std::uint64_t seed = 100;
  for (double scale : kScales)
    for (bool flat : {false, true})
      for (HmmTopology topology : {HmmTopology::kLeftRight, HmmTopology::kErgodic})
        for (int states : {2, 6, 20}) {
          SCOPED_TRACE("scale " + std::to_string(scale) + (flat ? " flat" : "") + " states " + std::to_string(states) +
                       (topology == HmmTopology::kErgodic ? " ergodic" : " left-right"));
          std::mt19937_64 rng(++seed);
          // 20 states on 25-sample sequences: almost more states than the data supports
          const auto sequences = Sequences(3, 25, 2, scale, flat, rng);
          HmmOptions options;
          options.states = states;
          options.topology = topology;
          options.reg = 1e-6 * scale * scale;
          options.max_iter = 30;
          HmmFit fit;
          try {
            fit = FitHmm(sequences, options);
          } catch (const InputError& e) {
            ADD_FAILURE() << "refused: " << e.what();
            continue;
          }
          ASSERT_TRUE(Stochastic(fit.model.transition));
          ASSERT_TRUE(Stochastic(fit.model.initial.transpose()));
          ASSERT_TRUE(ValidMixture(fit.model.states, 2) || fit.model.states.weights.size() == 0);
          for (int k = 0; k < fit.model.K(); ++k) ASSERT_TRUE(SymmetricPositiveDefinite(fit.model.states.covariances[k]));
          std::vector<double> per_sample = fit.history;
          EXPECT_TRUE(NonDecreasing(per_sample));
          for (const Eigen::MatrixXd& s : sequences) {
            const HmmForward forward = Forward(fit.model, s);
            ASSERT_TRUE(std::isfinite(forward.loglik));
            ASSERT_TRUE(Stochastic(forward.alpha));
          }
          // far from the data the forward pass still normalises (log-domain rescaling)
          const HmmForward far = Forward(fit.model, sequences[0] * 1e3);
          ASSERT_TRUE(Stochastic(far.alpha));
        }
}

}  // namespace
}  // namespace hst::core
