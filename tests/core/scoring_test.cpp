#include "core/scoring.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/LU>

#include "core/error.h"

namespace hst::core {
namespace {

// one Gaussian over (t, x): mean (1, 2), var_t = 4, var_x = 1, cov = 1 -> E[x | t] = 2 + (t - 1) / 4
SkillModel OneGaussian() {
  SkillModel m;
  m.features = {"t", "x"};
  m.gmm.weights = Eigen::VectorXd::Ones(1);
  m.gmm.means = (Eigen::MatrixXd(1, 2) << 1.0, 2.0).finished();
  m.gmm.covariances = {(Eigen::MatrixXd(2, 2) << 4.0, 1.0, 1.0, 1.0).finished()};
  m.input_range = InputRange{0.0, 4.0};
  m.expected_duration = 3.0;
  return m;
}

double LogGaussian2(const Eigen::Vector2d& p, const Eigen::Vector2d& mu, const Eigen::Matrix2d& S) {
  const Eigen::Vector2d d = p - mu;
  return -std::log(2.0 * std::numbers::pi) - 0.5 * std::log(S.determinant()) - 0.5 * d.dot(S.inverse() * d);
}

TEST(Scoring, KnownAnswerForOneGaussian) {
  const SkillModel m = OneGaussian();
  // a trial on the regression line shifted up by 0.5, from t = 0 to 4 (duration 4 vs expected 3)
  Demonstration trial;
  trial.input = Eigen::VectorXd::LinSpaced(5, 0.0, 4.0);
  trial.values.resize(5, 1);
  for (int i = 0; i < 5; ++i) trial.values(i, 0) = 2.0 + (trial.input(i) - 1.0) / 4.0 + 0.5;

  const TrialScore s = ScoreTrial(m, trial);
  double expected = 0.0;
  for (int i = 0; i < 5; ++i)
    expected += LogGaussian2({trial.input(i), trial.values(i, 0)}, {1.0, 2.0}, m.gmm.covariances[0]);
  EXPECT_NEAR(s.loglik, expected, 1e-10);
  EXPECT_NEAR(s.loglik_mean, expected / 5.0, 1e-10);
  EXPECT_EQ(s.n, 5);
  EXPECT_NEAR(s.rmse, 0.5, 1e-12);  // exactly the shift
  EXPECT_NEAR(s.duration, 4.0, 1e-15);
  ASSERT_TRUE(s.duration_error.has_value());
  EXPECT_NEAR(*s.duration_error, 1.0, 1e-15);
}

TEST(Scoring, DtwDistanceIsTheMeanDistancePerMatchedPair) {
  // a flat model (no t-x covariance): the reproduction is x = 2 everywhere; a trial at x = 2.5 is
  // 0.5 from every reproduction sample, so the diagonal path of 5 pairs costs 2.5
  SkillModel m = OneGaussian();
  m.gmm.covariances[0](0, 1) = m.gmm.covariances[0](1, 0) = 0.0;
  Demonstration trial;
  trial.input = Eigen::VectorXd::LinSpaced(5, 0.0, 4.0);
  trial.values = Eigen::VectorXd::Constant(5, 2.5);
  const TrialScore s = ScoreTrial(m, trial);
  EXPECT_EQ(s.dtw_path_length, 5);
  EXPECT_NEAR(s.dtw_cost, 2.5, 1e-12);
  EXPECT_NEAR(s.dtw, 0.5, 1e-12);
  EXPECT_NEAR(s.rmse, 0.5, 1e-12);
}

TEST(Scoring, TheExpectedTrajectoryScoresZeroDistanceWhateverItsTiming) {
  SkillModel m = OneGaussian();
  // a slow trial: the reproduction's shape over t in [0, 4] but lasting 8 time units
  Demonstration trial;
  trial.input = Eigen::VectorXd::LinSpaced(9, 0.0, 8.0);
  trial.values.resize(9, 1);
  for (int i = 0; i < 9; ++i) trial.values(i, 0) = 2.0 + (trial.input(i) / 2.0 - 1.0) / 4.0;
  m.expected_duration.reset();
  const TrialScore s = ScoreTrial(m, trial);
  EXPECT_NEAR(s.dtw, 0.0, 1e-12);           // same shape
  EXPECT_GT(s.rmse, 0.1);                   // but late at every time
  EXPECT_FALSE(s.duration_error.has_value());  // the model does not know its duration
}

TEST(Scoring, AppliesTheModelsPreprocessing) {
  SkillModel m = OneGaussian();
  m.preprocessing.resample = 4;
  m.preprocessing.time = TimeNormalisation::kStep;
  m.gmm.means(0, 0) = 2.5;  // centred on steps 1..4
  Demonstration trial;
  trial.input = Eigen::VectorXd::LinSpaced(31, 10.0, 13.0);
  trial.values = Eigen::VectorXd::Constant(31, 2.0);
  const TrialScore s = ScoreTrial(m, trial);
  EXPECT_EQ(s.n, 4);
  double expected = 0.0;
  for (int step = 1; step <= 4; ++step) expected += LogGaussian2({step, 2.0}, {2.5, 2.0}, m.gmm.covariances[0]);
  EXPECT_NEAR(s.loglik, expected, 1e-10);
  EXPECT_NEAR(s.duration, 3.0, 1e-12);  // measured before preprocessing
}

TEST(Scoring, MixtureLogLikelihoodIsTheLogSumOfComponents) {
  SkillModel m;
  m.features = {"t", "x"};
  m.gmm.weights = Eigen::Vector2d(0.3, 0.7);
  m.gmm.means = (Eigen::MatrixXd(2, 2) << 0.0, 0.0, 2.0, 1.0).finished();
  m.gmm.covariances = {(Eigen::MatrixXd(2, 2) << 1.0, 0.2, 0.2, 0.5).finished(),
                       (Eigen::MatrixXd(2, 2) << 0.8, -0.1, -0.1, 0.3).finished()};
  Demonstration trial;
  trial.input = Eigen::Vector3d(0.0, 1.0, 2.5);
  trial.values = Eigen::Vector3d(0.1, 0.4, 1.2);
  const TrialScore s = ScoreTrial(m, trial);
  double expected = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d p(trial.input(i), trial.values(i, 0));
    expected += std::log(0.3 * std::exp(LogGaussian2(p, m.gmm.means.row(0), m.gmm.covariances[0])) +
                         0.7 * std::exp(LogGaussian2(p, m.gmm.means.row(1), m.gmm.covariances[1])));
  }
  EXPECT_NEAR(s.loglik, expected, 1e-10);
}

TEST(Scoring, DefaultRangeOfAMinimalModelSpansTheComponents) {
  SkillModel m = OneGaussian();
  m.input_range.reset();
  const InputRange r = DefaultInputRange(m);
  EXPECT_DOUBLE_EQ(r.min, 1.0 - 4.0);  // mean - 2 sd, sd = 2
  EXPECT_DOUBLE_EQ(r.max, 1.0 + 4.0);
  const Eigen::MatrixXd rows = ReproduceMean(m, 3);
  EXPECT_DOUBLE_EQ(rows(1, 0), 1.0);
  EXPECT_NEAR(rows(1, 1), 2.0, 1e-12);
}

TEST(Scoring, LongTrialsAreResampledForDtwOnly) {
  SkillModel m = OneGaussian();
  Demonstration trial;
  trial.input = Eigen::VectorXd::LinSpaced(5000, 0.0, 4.0);
  trial.values = (2.0 + (trial.input.array() - 1.0) / 4.0).matrix();
  const TrialScore s = ScoreTrial(m, trial);
  EXPECT_EQ(s.n, 5000);  // every sample is scored
  EXPECT_GE(s.dtw_path_length, kScoringDtwSamples);
  EXPECT_LT(s.dtw_path_length, 2 * kScoringDtwSamples);
  EXPECT_NEAR(s.dtw, 0.0, 1e-9);
  EXPECT_NEAR(s.rmse, 0.0, 1e-12);
}

TEST(Scoring, WrongChannelCountIsAnInputError) {
  Demonstration trial;
  trial.input = Eigen::Vector2d(0.0, 1.0);
  trial.values = Eigen::MatrixXd::Zero(2, 2);
  EXPECT_THROW(ScoreTrial(OneGaussian(), trial), InputError);
}

}  // namespace
}  // namespace hst::core
