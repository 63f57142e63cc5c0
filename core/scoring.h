// Scoring a trial (a trainee's attempt, or a demo) against a learned skill.
//
// The trial is preprocessed exactly as the model's demos were (resampling, smoothing, time
// normalisation from SkillModel::preprocessing), then:
//   - loglik, loglik_mean: total and mean per-point log-likelihood of the points [input, outputs]
//     under the GMM; the paper's score (Sec. IV.B-C, Figs. 11-12), compared with the model's
//     expected_loglik_mean (what the teacher's own demos score)
//   - rmse: root mean square Euclidean distance between the trial's outputs and the GMR mean at
//     the trial's own (normalised) inputs, in the outputs' units (metres for x, y, z)
//   - dtw: the mean Euclidean distance per matched pair along the DTW path between the trial's
//     outputs and the GMR reproduction (evenly spaced over the model's training input range, as
//     many samples as the preprocessed trial, at most kScoringDtwSamples: longer sequences are
//     resampled in normalised time first); dtw_cost is the path's summed distance. Unlike rmse it
//     does not punish a trial for being early or late, only for the shape
//   - duration_error: the trial's input span (duration in seconds when the input is time) minus
//     the model's expected_duration (the demos' mean); positive = slower than the teacher
#pragma once

#include <optional>

#include "core/demo_set.h"
#include "core/skill_model.h"

namespace hst::core {

// longest sequences DTW compares in a score (bounds its N x M path memory to 4 MB)
constexpr int kScoringDtwSamples = 2000;

// clang-format off
struct TrialScore {
  double loglik = 0.0;                   // total log-likelihood of the preprocessed trial
  double loglik_mean = 0.0;              // per point
  int n = 0;                             // points scored (samples after preprocessing)
  double rmse = 0.0;                     // RMS distance to the GMR mean, output units
  double dtw = 0.0;                      // mean distance per DTW-matched pair, output units
  double dtw_cost = 0.0;                 // summed distance along the DTW path
  int dtw_path_length = 0;               // pairs on the path
  double duration = 0.0;                 // the trial's input span (before preprocessing)
  std::optional<double> duration_error;  // duration - the model's expected duration; empty when the
                                         // model does not know it (a minimal file)
};
// clang-format on

// score one trial: input column and channels in the model's feature order (features[1..]).
// Throws InputError when the trial's channel count does not match or it is too short to
// preprocess.
TrialScore ScoreTrial(const SkillModel& model, const Demonstration& trial);

// the GMR mean over the model's input range: `steps` evenly spaced inputs (both ends included)
// from the stored training range, or from the components' input means +- 2 standard deviations
// when the model has no range (a minimal file); rows [input, outputs...]          (steps x D)
Eigen::MatrixXd ReproduceMean(const SkillModel& model, int steps);

// the input range reproduction uses by default (see ReproduceMean)
InputRange DefaultInputRange(const SkillModel& model);

}  // namespace hst::core
