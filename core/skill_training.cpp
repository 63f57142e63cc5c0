#include "core/skill_training.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/preprocess.h"
#include "core/scoring.h"

namespace hst::core {

namespace {

SelectionRecord RecordOf(const SelectionResult& s) {
  SelectionRecord r;
  r.method = SelectionMethodName(s.method);
  r.K = s.K;
  r.seconds = s.seconds;
  r.reason = s.reason;
  r.direction_counts = s.direction.per_demo;
  if (s.direction.K > 0) r.chosen["direction"] = s.direction.K;
  if (s.incremental.K > 0) r.chosen["incremental"] = s.incremental.K;
  if (!s.sweep.table.empty()) {
    r.kmax = s.sweep.table.back().K;
    for (const CriterionRow& row : s.sweep.table)
      r.table.push_back({row.K, row.loglik, row.aic, row.bic, row.caic, row.bic_lambda});
    r.chosen["aic"] = s.sweep.chosen.aic;
    r.chosen["bic"] = s.sweep.chosen.bic;
    r.chosen["caic"] = s.sweep.chosen.caic;
    r.chosen["bic_lambda"] = s.sweep.chosen.bic_lambda;
  }
  return r;
}

}  // namespace

SkillTrainingResult TrainSkillModel(const DemoSet& demos, const SkillTrainingOptions& options) {
  if (demos.demo_count() == 0) throw InputError("no demonstrations to learn from");
  const DemoSet pre = Preprocess(demos, options.preprocessing);
  SkillTrainingResult result;
  int K = 0;
  if (options.components) {
    K = *options.components;
    if (K < 1) throw InputError("the number of components must be at least 1 (got " + std::to_string(K) + ")");
  } else {
    result.selection = SelectComponentCount(pre, options.selection);
    K = result.selection.K;
  }
  const Eigen::MatrixXd data = pre.Stacked();
  EmOptions em = options.selection.em;
  em.components = K;
  result.fit = FitGaussianMixture(data, em);

  SkillModel& m = result.model;
  m.features = pre.StackedNames();
  m.gmm = result.fit.model;
  m.preprocessing = options.preprocessing;
  if (options.components) {
    SelectionRecord r;
    r.method = "fixed";
    r.K = K;
    m.selection = r;
  } else {
    m.selection = RecordOf(result.selection);
  }
  TrainingRecord t;
  t.loglik = result.fit.loglik;
  t.loglik_mean = result.fit.loglik_mean;
  t.bic = ComputeCriteria(result.fit.loglik, K, m.D(), static_cast<int>(data.rows()), 0.01).bic;
  t.iterations = result.fit.iterations;
  t.converged = result.fit.converged;
  t.seconds = result.fit.seconds;
  t.n = static_cast<int>(data.rows());
  t.demos = demos.demo_count();
  t.init = em.init == EmInit::kTimeBins ? "tbins" : "kmeans";
  t.tol = em.tol;
  t.reg = em.reg;
  t.max_iter = em.max_iter;
  t.seed = em.seed;
  m.training = t;
  m.input_range = InputRange{data.col(0).minCoeff(), data.col(0).maxCoeff()};

  // what the teacher's own demos score, and how long they take: the trainee's targets
  double duration_sum = 0.0, duration_sq = 0.0, score_sum = 0.0;
  for (const Demonstration& d : demos.demos) {
    const double span = d.input(d.samples() - 1) - d.input(0);
    duration_sum += span;
    duration_sq += span * span;
  }
  const double n = demos.demo_count();
  m.expected_duration = duration_sum / n;
  m.duration_sd = std::sqrt(std::max(0.0, duration_sq / n - (duration_sum / n) * (duration_sum / n)));
  for (const Demonstration& d : demos.demos) score_sum += ScoreTrial(m, d).loglik_mean;
  m.expected_loglik_mean = score_sum / n;
  return result;
}

}  // namespace hst::core
