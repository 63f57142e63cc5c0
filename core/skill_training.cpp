#include "core/skill_training.h"

#include <chrono>
#include <cmath>

#include "core/dtw.h"
#include "core/error.h"

namespace hst::core {

namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

const char* EmInitName(EmInit init) {
  switch (init) {
    case EmInit::kKMeans: return "kmeans";
    case EmInit::kTimeBins: return "tbins";
    case EmInit::kGiven: return "file";
    case EmInit::kLabels: return "labels";
  }
  return "kmeans";
}

SelectionRecord ToSelectionRecord(const SelectionResult& result, const SelectionOptions& options) {
  SelectionRecord record;
  record.method = SelectionMethodName(result.method);
  record.K = result.K;
  record.seconds = result.seconds;
  record.lambda = options.lambda;
  record.reason = result.reason;
  for (const CriterionRow& row : result.sweep.table) {
    record.table.push_back({row.K, row.loglik, row.aic, row.bic, row.caic, row.bic_lambda});
    record.kmax = std::max(record.kmax, row.K);
  }
  if (!result.sweep.table.empty()) {
    record.chosen["aic"] = result.sweep.chosen.aic;
    record.chosen["bic"] = result.sweep.chosen.bic;
    record.chosen["caic"] = result.sweep.chosen.caic;
    record.chosen["bic_lambda"] = result.sweep.chosen.bic_lambda;
  }
  if (result.direction.K > 0) {
    record.chosen["direction"] = result.direction.K;
    record.direction_counts = result.direction.per_demo;
  }
  if (result.incremental.K > 0) record.chosen["incremental"] = result.incremental.K;
  return record;
}

SkillTrainingResult TrainSkill(const DemoSet& demos, const SkillTrainingOptions& options) {
  if (demos.demo_count() < 1) throw InputError("no demonstrations to learn from");
  SkillTrainingResult result;

  // the demos as they will be fitted
  result.prepared = Preprocess(demos, options.preprocessing);
  if (options.align_dtw && result.prepared.demo_count() > 1) result.prepared = AlignDemos(result.prepared).aligned;
  const Eigen::MatrixXd data = result.prepared.Stacked();
  const int N = static_cast<int>(data.rows()), D = static_cast<int>(data.cols());

  // K: given, taken from the start file, or estimated
  EmOptions em = options.em;
  int K = options.components;
  if (em.init == EmInit::kGiven) {
    if (em.initial.D() != D)
      throw InputError("the initial model has " + std::to_string(em.initial.D()) + " dimensions but the data has " +
                       std::to_string(D) + " (" + std::to_string(D - 1) + " channels and the input)");
    if (K != 0 && K != em.initial.K())
      throw InputError("--k " + std::to_string(K) + " differs from the " + std::to_string(em.initial.K()) +
                       " components of the initial model");
    K = em.initial.K();
  }
  SelectionOptions selection = options.selection;
  selection.em = em;
  selection.restarts = options.restarts;
  if (K == 0) {
    if (em.init != EmInit::kKMeans && em.init != EmInit::kTimeBins)
      throw InputError("estimating K needs a k-means or time-bin start (--init kmeans|tbins)");
    result.selection = SelectComponentCount(result.prepared, selection);
    if (result.selection->cancelled) throw InputError("the selection of K was cancelled");
    K = result.selection->K;
  }
  if (K > N) throw InputError("K = " + std::to_string(K) + " is more components than the " + std::to_string(N) + " points");

  // EM: the best of `restarts` seeds (one fit for a deterministic start)
  const auto start = std::chrono::steady_clock::now();
  em.components = K;
  const int fits = em.init == EmInit::kKMeans ? std::max(1, options.restarts) : 1;
  for (int r = 0; r < fits; ++r) {
    EmOptions attempt = em;
    attempt.seed = em.seed + static_cast<std::uint64_t>(r);
    EmResult fit = FitGaussianMixture(data, attempt);
    if (r == 0 || fit.loglik > result.fit.loglik) result.fit = std::move(fit);
  }
  const double seconds = SecondsSince(start);
  for (const std::string& w : result.fit.warnings) result.notes.push_back(w);

  // the model and what it needs to be used and judged later
  SkillModel& model = result.model;
  model.features = result.prepared.StackedNames();
  model.gmm = result.fit.model;
  model.preprocessing = options.preprocessing;
  model.alignment = options.align_dtw ? "dtw" : "none";
  if (result.selection) {
    model.selection = ToSelectionRecord(*result.selection, selection);
    for (const std::string& note : result.selection->sweep.notes) result.notes.push_back(note);
  } else {
    SelectionRecord fixed;
    fixed.method = em.init == EmInit::kGiven ? "file" : "fixed";
    fixed.K = K;
    model.selection = fixed;
  }
  TrainingRecord training;
  training.loglik = result.fit.loglik;
  training.loglik_mean = result.fit.loglik_mean;
  training.bic = ComputeCriteria(result.fit.loglik, K, D, N, selection.lambda).bic;
  training.iterations = result.fit.iterations;
  training.converged = result.fit.converged;
  training.seconds = seconds;
  training.n = N;
  training.demos = result.prepared.demo_count();
  training.init = EmInitName(em.init);
  training.tol = em.tol;
  training.reg = em.reg;
  training.max_iter = em.max_iter;
  training.seed = em.seed;
  model.training = training;
  model.input_range = InputRange{data.col(0).minCoeff(), data.col(0).maxCoeff()};

  // the raw demos' durations, and their scores as trials: what a trainee is measured against
  double sum = 0.0, sum_squares = 0.0;
  for (const Demonstration& d : demos.demos) {
    const double span = d.input(d.samples() - 1) - d.input(0);
    sum += span;
    sum_squares += span * span;
  }
  const double M = static_cast<double>(demos.demo_count());
  model.expected_duration = sum / M;
  model.duration_sd = std::sqrt(std::max(0.0, sum_squares / M - (sum / M) * (sum / M)));
  double loglik_mean = 0.0;
  for (const Demonstration& d : demos.demos) {
    result.demo_scores.push_back(ScoreTrial(model, d));
    loglik_mean += result.demo_scores.back().loglik_mean;
  }
  model.expected_loglik_mean = loglik_mean / M;
  return result;
}

}  // namespace hst::core
