// A learned skill: the Gaussian mixture over [input, channels...] plus everything needed to use
// it again on new data (which columns, how they were preprocessed) and to judge it (how it was
// chosen and trained, what the teacher's own demos score). Stored by core/model_io.h.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/gaussian_mixture.h"
#include "core/preprocess.h"

namespace hst::core {

// clang-format off

// one row of the criterion sweep over K
struct SelectionRow {
  int K = 0;                             // number of components
  double loglik = 0.0;                   // total log-likelihood of the training data
  double aic = 0.0;                      // -2 log L + 2 nu
  double bic = 0.0;                      // -2 log L + nu ln N
  double caic = 0.0;                     // -2 log L + nu (ln N + 1)
  double bic_lambda = 0.0;               // -2 log L + lambda nu ln N (thesis)
};

// how the number of components was chosen
struct SelectionRecord {
  std::string method = "fixed";          // fixed | auto | direction | aic | bic | caic | bic-lambda | incremental
  int K = 0;                             // the K that was used
  double seconds = 0.0;                  // time the selection took, s
  int kmax = 0;                          // largest K of the sweep (0 = no sweep)
  double lambda = 0.01;                  // lambda of BIC_lambda
  std::vector<SelectionRow> table;       // the sweep, K = 1..kmax (empty when not run)
  std::map<std::string, int> chosen;     // K picked by each criterion run: aic, bic, caic, bic_lambda,
                                         // direction, incremental
  std::vector<int> direction_counts;     // direction-change count of each demo (empty when not run)
  std::string reason;                    // one sentence on why this K (for auto)
};

// how EM went
struct TrainingRecord {
  double loglik = 0.0;                   // total log-likelihood of the training points
  double loglik_mean = 0.0;              // per point
  double bic = 0.0;                      // BIC of the fitted model
  int iterations = 0;                    // EM iterations run
  bool converged = false;                // stopped by tol rather than max_iter
  double seconds = 0.0;                  // EM wall time, s
  int n = 0;                             // training points (rows)
  int demos = 0;                         // demonstrations
  std::string init = "kmeans";           // kmeans | tbins | file
  double tol = 1e-6;                     // stop when the mean per-point log-likelihood changes less
  double reg = 1e-6;                     // added to every covariance diagonal
  int max_iter = 100;                    // iteration limit
  unsigned long long seed = 0;           // k-means seed
};

// the input values the model was trained on (after preprocessing)
struct InputRange {
  double min = 0.0;
  double max = 1.0;
};

struct SkillModel {
  std::vector<std::string> features;     // column names, the input first                     (D)
  GaussianMixture gmm;                   // over [input, channels...]                          (K, D)
  PreprocessOptions preprocessing;       // applied to demos and to every trial scored against it
  std::string alignment = "none";        // none | dtw (demos aligned to their medoid before fitting)

  // everything below is optional: a minimal file from another tool has none of it
  std::optional<SelectionRecord> selection;
  std::optional<TrainingRecord> training;
  std::optional<InputRange> input_range; // for reproduce defaults
  std::optional<double> expected_loglik_mean;  // mean per-point log-likelihood of the teacher's
                                               // (preprocessed) demos: the score a trial aims at
  std::optional<double> expected_duration;     // mean input span of the raw demos (s when the input is time)
  std::optional<double> duration_sd;           // their standard deviation

  int K() const { return gmm.K(); }
  int D() const { return gmm.D(); }
  const std::string& input_name() const { return features.front(); }
  std::vector<std::string> output_names() const { return {features.begin() + 1, features.end()}; }
};

// clang-format on

}  // namespace hst::core
