#include "core/skill_training.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/csv_io.h"
#include "core/error.h"

namespace hst::core {
namespace {

DemoSet Skill(const std::string& name) {
  return ReadDemoSet(std::string(HST_ASSETS_DIR) + "/skills/" + name + "/demos.csv");
}

// the paper's preprocessing: 40 samples, moving average over 4, the step index as input
SkillTrainingOptions PaperOptions() {
  SkillTrainingOptions o;
  o.preprocessing.resample = 40;
  o.preprocessing.smooth = 4;
  o.preprocessing.time = TimeNormalisation::kStep;
  return o;
}

// the best of `restarts` k-means-started fits from seeds seed, seed+1, ... (first on a tie)
EmResult BestOfSeeds(const Eigen::MatrixXd& data, EmOptions em, int K, int restarts) {
  em.components = K;
  EmResult best;
  for (int r = 0; r < restarts; ++r) {
    EmOptions attempt = em;
    attempt.seed = em.seed + static_cast<std::uint64_t>(r);
    EmResult fit = FitGaussianMixture(data, attempt);
    if (r == 0 || fit.loglik > best.loglik) best = std::move(fit);
  }
  return best;
}

void ExpectSameMixture(const GaussianMixture& a, const GaussianMixture& b) {
  ASSERT_EQ(a.K(), b.K());
  ASSERT_EQ(a.D(), b.D());
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.means, b.means);
  for (int k = 0; k < a.K(); ++k) EXPECT_EQ(a.covariances[k], b.covariances[k]) << "component " << k;
}

// auto's K is the BIC minimum or, within 2 of it, the K nearest the direction estimate
void ExpectAutoRule(const SelectionResult& selection) {
  double lowest = INFINITY;
  for (const CriterionRow& row : selection.sweep.table) lowest = std::min(lowest, row.bic);
  ASSERT_GE(static_cast<int>(selection.sweep.table.size()), selection.K);
  EXPECT_LE(selection.sweep.table[static_cast<std::size_t>(selection.K - 1)].bic, lowest + 2.0);
  EXPECT_EQ(selection.sweep.chosen.bic == selection.K, selection.reason.rfind("BIC minimum at K=", 0) == 0) << selection.reason;
}

TEST(TrainSkill, EstimatesKOnTheThreeStrokeSkillAndKeepsTheSweepsModel) {
  const DemoSet demos = Skill("pull-left-right-forward");
  SkillTrainingOptions o = PaperOptions();
  const SkillTrainingResult r = TrainSkill(demos, o);
  ASSERT_TRUE(r.selection.has_value());
  // the direction estimate counts the three strokes; the BIC sweep needs at least one component
  // per stroke, and (curved strokes, rests at the turns) a few more but not many per stroke
  EXPECT_EQ(r.selection->direction.K, 3);
  EXPECT_EQ(r.selection->direction.per_demo.size(), 5u);
  EXPECT_GE(r.model.K(), 3);
  EXPECT_LE(r.model.K(), 9);
  ExpectAutoRule(*r.selection);
  EXPECT_EQ(r.model.K(), r.selection->K);
  EXPECT_EQ(r.model.selection->method, "auto");
  EXPECT_EQ(r.model.selection->K, r.model.K());
  EXPECT_EQ(r.model.selection->table.size(), r.selection->sweep.table.size());
  EXPECT_EQ(r.model.selection->chosen.at("direction"), 3);
  EXPECT_EQ(r.model.selection->reason, r.selection->reason);

  // the fitted model is the sweep's model at the chosen K (same data, same seeds)
  const int K = r.model.K();
  ASSERT_GE(static_cast<int>(r.selection->sweep.models.size()), K);
  ExpectSameMixture(r.model.gmm, r.selection->sweep.models[static_cast<std::size_t>(K - 1)]);
  EXPECT_DOUBLE_EQ(r.model.training->loglik, r.selection->sweep.table[static_cast<std::size_t>(K - 1)].loglik);
  EXPECT_DOUBLE_EQ(r.model.training->bic, r.selection->sweep.table[static_cast<std::size_t>(K - 1)].bic);

  // what the model records about its data
  EXPECT_EQ(r.model.features, (std::vector<std::string>{"t", "x", "y", "z"}));
  EXPECT_EQ(r.model.training->n, 5 * 40);
  EXPECT_EQ(r.model.training->demos, 5);
  EXPECT_EQ(r.model.input_range->min, 1.0);
  EXPECT_EQ(r.model.input_range->max, 40.0);
}

TEST(TrainSkill, EstimatesKOnTheFourStrokeLoop) {
  const SkillTrainingResult r = TrainSkill(Skill("lift-push-lower-return"), PaperOptions());
  EXPECT_EQ(r.selection->direction.K, 4);
  EXPECT_GE(r.model.K(), 4);
  EXPECT_LE(r.model.K(), 12);
  ExpectAutoRule(*r.selection);
  ExpectSameMixture(r.model.gmm, r.selection->sweep.models[static_cast<std::size_t>(r.model.K() - 1)]);
}

TEST(TrainSkill, FixedKIsHonouredAndEqualsEmFromTheSameSeeds) {
  const DemoSet demos = Skill("pull-left-right-forward");
  for (const int K : {1, 2, 5}) {
    SkillTrainingOptions o = PaperOptions();
    o.components = K;
    o.em.seed = 11;
    o.restarts = 3;
    const SkillTrainingResult r = TrainSkill(demos, o);
    EXPECT_FALSE(r.selection.has_value());
    ASSERT_EQ(r.model.K(), K);
    EXPECT_EQ(r.model.selection->method, "fixed");
    EXPECT_EQ(r.model.selection->K, K);
    EXPECT_TRUE(r.model.selection->table.empty());

    const Eigen::MatrixXd data = Preprocess(demos, o.preprocessing).Stacked();
    const EmResult expected = BestOfSeeds(data, o.em, K, 3);
    ExpectSameMixture(r.model.gmm, expected.model);
    EXPECT_EQ(r.model.training->loglik, expected.loglik);
    EXPECT_EQ(r.model.training->iterations, expected.iterations);
    EXPECT_EQ(r.model.training->seed, 11u);
    EXPECT_EQ(r.model.training->init, "kmeans");
    EXPECT_DOUBLE_EQ(r.model.training->bic, ComputeCriteria(expected.loglik, K, 4, 200, 0.01).bic);
  }
}

TEST(TrainSkill, MoreRestartsNeverLowerTheLikelihood) {
  const DemoSet demos = Skill("lift-push-lower-return");
  SkillTrainingOptions o = PaperOptions();
  o.components = 6;
  o.restarts = 1;
  const double one = TrainSkill(demos, o).model.training->loglik;
  o.restarts = 5;
  const double five = TrainSkill(demos, o).model.training->loglik;
  EXPECT_GE(five, one);
}

TEST(TrainSkill, AGivenStartIsEmFromThatStart) {
  const DemoSet demos = Skill("pull-left-right-forward");
  SkillTrainingOptions o = PaperOptions();
  o.components = 4;
  const GaussianMixture start = TrainSkill(demos, o).model.gmm;

  SkillTrainingOptions given = PaperOptions();
  given.em.init = EmInit::kGiven;
  given.em.initial = start;
  given.em.tol = 0.0;
  given.em.max_iter = 7;
  const SkillTrainingResult r = TrainSkill(demos, given);
  EXPECT_EQ(r.model.K(), 4);  // K taken from the start
  EXPECT_EQ(r.model.selection->method, "file");
  EXPECT_EQ(r.model.training->init, "file");
  EXPECT_EQ(r.model.training->iterations, 7);  // tol 0 runs exactly max_iter

  EmOptions em = given.em;
  em.components = 4;
  const EmResult expected = FitGaussianMixture(Preprocess(demos, given.preprocessing).Stacked(), em);
  ExpectSameMixture(r.model.gmm, expected.model);
}

TEST(TrainSkill, DemosScoreNearTheTrainingLikelihoodAndAShiftedTrialScoresLower) {
  const DemoSet demos = Skill("pull-left-right-forward");
  const SkillTrainingResult r = TrainSkill(demos, PaperOptions());
  ASSERT_EQ(r.demo_scores.size(), 5u);
  double sum = 0.0;
  for (const TrialScore& s : r.demo_scores) {
    EXPECT_EQ(s.n, 40);
    EXPECT_TRUE(std::isfinite(s.loglik_mean));
    sum += s.loglik_mean;
  }
  // without alignment the demos as trials are exactly the training points
  EXPECT_NEAR(*r.model.expected_loglik_mean, sum / 5.0, 1e-12);
  EXPECT_NEAR(*r.model.expected_loglik_mean, r.model.training->loglik_mean, 1e-9);

  // the mean raw duration is the timing reference
  double spans = 0.0;
  for (const Demonstration& d : demos.demos) spans += d.input(d.samples() - 1) - d.input(0);
  EXPECT_NEAR(*r.model.expected_duration, spans / 5.0, 1e-12);
  EXPECT_GT(*r.model.duration_sd, 0.0);

  // demo 1 moved 1 cm to the right: far less likely, and about 1 cm off the GMR mean
  Demonstration shifted = demos.demos.front();
  shifted.values.col(1).array() += 0.01;
  const TrialScore s = ScoreTrial(r.model, shifted);
  EXPECT_LT(s.loglik_mean, r.demo_scores.front().loglik_mean - 5.0);
  EXPECT_GT(s.rmse, r.demo_scores.front().rmse + 0.005);
}

TEST(TrainSkill, DtwAlignmentFitsTheAlignedDemos) {
  const DemoSet demos = Skill("pull-left-right-forward");
  SkillTrainingOptions o = PaperOptions();
  o.align_dtw = true;
  o.components = 3;
  const SkillTrainingResult r = TrainSkill(demos, o);
  EXPECT_EQ(r.model.alignment, "dtw");
  EXPECT_EQ(r.prepared.demo_count(), 5);
  EXPECT_EQ(r.prepared.total_samples(), 200);
  // aligned demos agree better with each other, so the model fits them at least as tightly
  SkillTrainingOptions plain = o;
  plain.align_dtw = false;
  EXPECT_GT(r.model.training->loglik_mean, TrainSkill(demos, plain).model.training->loglik_mean);
}

TEST(TrainSkill, BadInputIsAnInputError) {
  const DemoSet demos = Skill("pull-left-right-forward");
  DemoSet empty = demos;
  empty.demos.clear();
  EXPECT_THROW(TrainSkill(empty, PaperOptions()), InputError);

  SkillTrainingOptions too_many = PaperOptions();
  too_many.components = 201;  // 5 x 40 points
  EXPECT_THROW(TrainSkill(demos, too_many), InputError);

  SkillTrainingOptions wrong_d = PaperOptions();
  wrong_d.em.init = EmInit::kGiven;
  wrong_d.em.initial.weights = Eigen::VectorXd::Constant(1, 1.0);
  wrong_d.em.initial.means = Eigen::MatrixXd::Zero(1, 3);
  wrong_d.em.initial.covariances = {Eigen::MatrixXd::Identity(3, 3)};
  try {
    TrainSkill(demos, wrong_d);
    ADD_FAILURE() << "a 3-D start for 4-D data was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3 dimensions but the data has 4"), std::string::npos) << e.what();
  }

  SkillTrainingOptions k_mismatch = PaperOptions();
  k_mismatch.components = 2;
  k_mismatch.em.init = EmInit::kGiven;
  k_mismatch.em.initial = TrainSkill(demos, [] {
                            SkillTrainingOptions o = PaperOptions();
                            o.components = 3;
                            return o;
                          }())
                              .model.gmm;
  EXPECT_THROW(TrainSkill(demos, k_mismatch), InputError);

  // a single-sample demo cannot be resampled
  DemoSet short_demo = demos;
  short_demo.demos[2].input = short_demo.demos[2].input.head(1).eval();
  short_demo.demos[2].values = short_demo.demos[2].values.topRows(1).eval();
  EXPECT_THROW(TrainSkill(short_demo, PaperOptions()), InputError);
}

TEST(TrainSkill, EmInitNames) {
  EXPECT_STREQ(EmInitName(EmInit::kKMeans), "kmeans");
  EXPECT_STREQ(EmInitName(EmInit::kTimeBins), "tbins");
  EXPECT_STREQ(EmInitName(EmInit::kGiven), "file");
  EXPECT_STREQ(EmInitName(EmInit::kLabels), "labels");
}

}  // namespace
}  // namespace hst::core
