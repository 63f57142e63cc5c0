#include "core/scoring.h"

#include <algorithm>
#include <cmath>

#include "core/dtw.h"
#include "core/em.h"
#include "core/error.h"
#include "core/gmr.h"
#include "core/preprocess.h"

namespace hst::core {

namespace {

// GMR means at the given inputs (T), one row per input                              (T x O)
Eigen::MatrixXd GmrMeans(const SkillModel& model, const Eigen::VectorXd& inputs) {
  const GaussianMixtureRegression gmr(model.gmm);
  return gmr.Reproduce(inputs).means;
}

// rows [input, values...] of one demonstration                                      (T x D)
Eigen::MatrixXd Points(const Demonstration& d) {
  Eigen::MatrixXd points(d.samples(), 1 + d.values.cols());
  points.col(0) = d.input;
  points.rightCols(d.values.cols()) = d.values;
  return points;
}

}  // namespace

InputRange DefaultInputRange(const SkillModel& model) {
  if (model.input_range) return *model.input_range;
  // a minimal file: cover every component's input mean +- 2 standard deviations
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < model.K(); ++k) {
    const double sd = std::sqrt(model.gmm.covariances[k](0, 0));
    lo = std::min(lo, model.gmm.means(k, 0) - 2.0 * sd);
    hi = std::max(hi, model.gmm.means(k, 0) + 2.0 * sd);
  }
  return {lo, hi};
}

Eigen::MatrixXd ReproduceMean(const SkillModel& model, int steps) {
  HST_ASSERT(steps >= 2 && "a reproduction has at least two steps");
  const InputRange range = DefaultInputRange(model);
  const Eigen::VectorXd inputs = Eigen::VectorXd::LinSpaced(steps, range.min, range.max);
  Eigen::MatrixXd rows(steps, model.D());
  rows.col(0) = inputs;
  rows.rightCols(model.D() - 1) = GmrMeans(model, inputs);
  return rows;
}

TrialScore ScoreTrial(const SkillModel& model, const Demonstration& trial) {
  const int outputs = model.D() - 1;
  if (trial.values.cols() != outputs)
    throw InputError("the trial has " + std::to_string(trial.values.cols()) + " channels but the model predicts " +
                     std::to_string(outputs));
  if (trial.samples() < 2) throw InputError("a trial needs at least 2 samples to be scored");

  TrialScore score;
  score.duration = trial.input(trial.samples() - 1) - trial.input(0);
  if (model.expected_duration) score.duration_error = score.duration - *model.expected_duration;

  // the same preprocessing as the teacher's demos, then the paper's score
  const Demonstration p = Preprocess(trial, model.preprocessing);
  const auto ll = EvaluateLogLikelihood(model.gmm, Points(p));
  score.loglik = ll.total;
  score.loglik_mean = ll.mean;
  score.n = ll.points;

  // distance to the expected trajectory at the trial's own inputs
  const Eigen::MatrixXd expected = GmrMeans(model, p.input);
  score.rmse = std::sqrt((p.values - expected).rowwise().squaredNorm().mean());

  // shape distance to the reproduction, free of timing: DTW on at most kScoringDtwSamples
  const int samples = std::min(p.samples(), kScoringDtwSamples);
  const Demonstration compared = samples < p.samples() ? Resample(p, samples) : p;
  const Eigen::MatrixXd reproduction = ReproduceMean(model, std::max(samples, 2)).rightCols(outputs);
  const DtwResult dtw = Dtw(compared.values, reproduction);
  score.dtw_cost = dtw.cost;
  score.dtw_path_length = static_cast<int>(dtw.path.size());
  score.dtw = dtw.cost / static_cast<double>(dtw.path.size());
  return score;
}

}  // namespace hst::core
