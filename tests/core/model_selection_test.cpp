#include "core/model_selection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"

namespace hst::core {
namespace {

// 3 well separated 2-D clusters of 80 points
Eigen::MatrixXd ThreeClusters(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  const double centres[3][2] = {{0.0, 0.0}, {6.0, 0.0}, {0.0, 6.0}};
  Eigen::MatrixXd x(240, 2);
  for (int i = 0; i < 240; ++i)
    for (int j = 0; j < 2; ++j) x(i, j) = centres[i / 80][j] + (0.5 + 0.2 * (i / 80)) * g(rng);
  return x;
}

// demonstrations [t, x, y] of a three-stroke gesture (right, up, right), 60 samples each, with
// each demo's own small offsets and noise
std::vector<Eigen::MatrixXd> ThreeStrokeDemos(int demos, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  const double way[4][2] = {{0, 0}, {1, 0}, {1, 1}, {2, 1}};
  std::vector<Eigen::MatrixXd> out;
  for (int m = 0; m < demos; ++m) {
    Eigen::MatrixXd d(60, 3);
    const double dx = 0.02 * g(rng), dy = 0.02 * g(rng);
    for (int i = 0; i < 60; ++i) {
      const int leg = std::min(i / 20, 2);
      const double u = (i - leg * 20) / 20.0;
      d(i, 0) = i / 59.0;
      d(i, 1) = way[leg][0] + u * (way[leg + 1][0] - way[leg][0]) + dx + 0.01 * g(rng);
      d(i, 2) = way[leg][1] + u * (way[leg + 1][1] - way[leg][1]) + dy + 0.01 * g(rng);
    }
    out.push_back(d);
  }
  return out;
}

TEST(Criteria, ArithmeticByHand) {
  EXPECT_EQ(FreeParameters(1, 1), 2);
  EXPECT_EQ(FreeParameters(2, 3), 1 + 6 + 12);
  EXPECT_EQ(FreeParameters(7, 4), 6 + 28 + 70);
  const InformationCriteria c = ComputeCriteria(-100.0, 2, 3, 50, 0.01);
  EXPECT_EQ(c.free_parameters, 19);
  EXPECT_DOUBLE_EQ(c.aic, 200.0 + 38.0);
  EXPECT_DOUBLE_EQ(c.bic, 200.0 + 19.0 * std::log(50.0));
  EXPECT_DOUBLE_EQ(c.caic, 200.0 + 19.0 * (std::log(50.0) + 1.0));
  EXPECT_DOUBLE_EQ(c.bic_lambda, 200.0 + 0.19 * std::log(50.0));
}

TEST(Criteria, MethodNamesRoundTrip) {
  for (const SelectionMethod m : {SelectionMethod::kAuto, SelectionMethod::kDirection, SelectionMethod::kAic,
                                  SelectionMethod::kBic, SelectionMethod::kCaic, SelectionMethod::kBicLambda,
                                  SelectionMethod::kIncremental})
    EXPECT_EQ(ParseSelectionMethod(SelectionMethodName(m)), m);
  EXPECT_EQ(ParseSelectionMethod("bic-lambda"), SelectionMethod::kBicLambda);
  EXPECT_FALSE(ParseSelectionMethod("BIC").has_value());
}

TEST(Sweep, PicksTheTrueNumberOfClusters) {
  const Eigen::MatrixXd x = ThreeClusters(1);
  SelectionOptions o;
  o.kmax = 7;
  const CriterionSweep s = SweepCriteria(x, o);
  ASSERT_EQ(s.table.size(), 7u);
  ASSERT_EQ(s.models.size(), 7u);
  EXPECT_EQ(s.chosen.bic, 3);
  EXPECT_EQ(s.chosen.caic, 3);
  EXPECT_FALSE(s.cancelled);
  for (std::size_t i = 0; i < s.table.size(); ++i) {
    const CriterionRow& row = s.table[i];
    EXPECT_EQ(row.K, static_cast<int>(i) + 1);
    const InformationCriteria c = ComputeCriteria(row.loglik, row.K, 2, 240, 0.01);
    EXPECT_DOUBLE_EQ(row.bic, c.bic);
    EXPECT_DOUBLE_EQ(row.aic, c.aic);
    EXPECT_DOUBLE_EQ(row.bic_lambda, c.bic_lambda);
    EXPECT_EQ(row.free_parameters, c.free_parameters);
    EXPECT_EQ(s.models[i].K(), row.K);
    EXPECT_NEAR(EvaluateLogLikelihood(s.models[i], x).total, row.loglik, 1e-8);
  }
  // the argmin really is the minimum
  for (const CriterionRow& row : s.table) EXPECT_GE(row.bic, s.table[2].bic);
}

TEST(Sweep, ProgressIsReportedAndCancels) {
  const Eigen::MatrixXd x = ThreeClusters(2);
  SelectionOptions o;
  o.kmax = 6;
  std::vector<int> seen;
  o.progress = [&](const SelectionProgress& p) {
    EXPECT_EQ(p.stage, "sweep");
    EXPECT_EQ(p.total, 6);
    seen.push_back(p.done);
    return p.done < 2;  // cancel after K = 2
  };
  const CriterionSweep s = SweepCriteria(x, o);
  EXPECT_TRUE(s.cancelled);
  EXPECT_EQ(s.table.size(), 2u);
  EXPECT_EQ(seen, (std::vector<int>{1, 2}));
  EXPECT_EQ(s.chosen.bic, 2) << "the argmin of what was done";
}

TEST(Sweep, KmaxIsCappedByThePointCount) {
  const Eigen::MatrixXd x = ThreeClusters(3).topRows(4);
  SelectionOptions o;
  o.kmax = 9;
  const CriterionSweep s = SweepCriteria(x, o);
  EXPECT_EQ(s.table.size(), 4u);
  ASSERT_FALSE(s.notes.empty());
  EXPECT_NE(s.notes[0].find("capped"), std::string::npos);
}

TEST(Incremental, StopsWhenBicStopsImproving) {
  const Eigen::MatrixXd x = ThreeClusters(4);
  SelectionOptions o;
  const IncrementalResult r = IncrementalKMeans(x, o);
  EXPECT_EQ(r.K, 3);
  EXPECT_EQ(r.stop_reason, "bic stopped improving");
  ASSERT_EQ(r.steps.size(), 4u) << "K = 4 was tried and did not improve";
  EXPECT_LT(r.steps[1].bic, r.steps[0].bic);
  EXPECT_LT(r.steps[2].bic, r.steps[1].bic);
  EXPECT_GE(r.steps[3].bic, r.steps[2].bic);
  EXPECT_EQ(r.model.K(), 3);
  EXPECT_NEAR(ComputeCriteria(EvaluateLogLikelihood(r.model, x).total, 3, 2, 240, 0.01).bic, r.steps[2].bic, 1e-6);
}

TEST(Incremental, StopsAtTheThreshold) {
  const Eigen::MatrixXd x = ThreeClusters(4);
  SelectionOptions o;
  const IncrementalResult full = IncrementalKMeans(x, o);
  // a threshold between BIC(1) and BIC(2) stops at K = 2
  o.bic_threshold = 0.5 * (full.steps[0].bic + full.steps[1].bic);
  const IncrementalResult r = IncrementalKMeans(x, o);
  EXPECT_EQ(r.K, 2);
  EXPECT_EQ(r.stop_reason, "bic reached the threshold");
  EXPECT_EQ(r.steps.size(), 2u);
  // and a cap
  o.bic_threshold.reset();
  o.kmax = 2;
  EXPECT_EQ(IncrementalKMeans(x, o).stop_reason, "reached kmax");
}

TEST(Select, AutoAgreesWithTheDirectionEstimateOnStrokes) {
  SelectionOptions o;
  const SelectionResult r = SelectComponentCount(ThreeStrokeDemos(5, 1), o);
  EXPECT_EQ(r.direction.K, 3);
  EXPECT_EQ(r.direction.per_demo, (std::vector<int>(5, 3)));
  EXPECT_EQ(r.K, 3) << r.reason;
  EXPECT_NE(r.reason.find("agrees"), std::string::npos) << r.reason;
  EXPECT_EQ(r.sweep.table.size(), 10u) << "automatic kmax: max(10, 2 x direction K)";
  EXPECT_GT(r.incremental.K, 0) << "every strategy is reported by default";
  EXPECT_GT(r.seconds, 0.0);
}

TEST(Select, EachMethodReportsItsOwnK) {
  const std::vector<Eigen::MatrixXd> demos = ThreeStrokeDemos(4, 2);
  SelectionOptions o;
  o.kmax = 6;
  o.method = SelectionMethod::kBic;
  o.all_strategies = false;
  SelectionResult r = SelectComponentCount(demos, o);
  EXPECT_EQ(r.K, r.sweep.chosen.bic);
  EXPECT_EQ(r.direction.K, 0) << "not run";
  EXPECT_EQ(r.incremental.K, 0) << "not run";
  o.method = SelectionMethod::kDirection;
  r = SelectComponentCount(demos, o);
  EXPECT_EQ(r.K, 3);
  EXPECT_TRUE(r.sweep.table.empty());
  o.method = SelectionMethod::kIncremental;
  r = SelectComponentCount(demos, o);
  EXPECT_EQ(r.K, r.incremental.K);
  EXPECT_GT(r.K, 0);
  o.method = SelectionMethod::kBicLambda;
  r = SelectComponentCount(demos, o);
  EXPECT_EQ(r.K, r.sweep.chosen.bic_lambda);
}

TEST(Select, BadInputIsAClearError) {
  SelectionOptions o;
  EXPECT_THROW(SelectComponentCount(std::vector<Eigen::MatrixXd>{}, o), InputError);
  std::vector<Eigen::MatrixXd> ragged = {Eigen::MatrixXd::Random(10, 3), Eigen::MatrixXd::Random(10, 4)};
  EXPECT_THROW(SelectComponentCount(ragged, o), InputError);
  const std::vector<Eigen::MatrixXd> demos = ThreeStrokeDemos(2, 3);
  o.kmax = -1;
  EXPECT_THROW(SelectComponentCount(demos, o), InputError);
  o = SelectionOptions{};
  o.restarts = 0;
  EXPECT_THROW(SelectComponentCount(demos, o), InputError);
  o = SelectionOptions{};
  o.em.init = EmInit::kGiven;
  EXPECT_THROW(SelectComponentCount(demos, o), InputError);
}

}  // namespace
}  // namespace hst::core
