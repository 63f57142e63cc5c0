// Estimating the number of Gaussian components K: every strategy of the paper and the thesis,
// each selectable and each reported with its K, its criterion values and its time.
//
//   direction    the paper's direction-change count (core/direction_change.h)
//   aic, bic, caic, bic-lambda
//                a sweep K = 1..kmax of EM fits, the argmin of the criterion:
//                  AIC  = -2 log L + 2 nu
//                  BIC  = -2 log L + nu ln N
//                  CAIC = -2 log L + nu (ln N + 1)
//                  BIC_lambda = -2 log L + lambda nu ln N   (the thesis' eq. 3.2, lambda = 0.01)
//                with nu = (K-1) + K D + K D (D+1) / 2 free parameters (weights, means, full
//                covariances; the thesis prints nu garbled, this is the standard count, as in
//                Calinon 2009 and scikit-learn) and L the likelihood of the N training points
//   incremental  the paper's baseline: k-means with one more centre at a time (K = 1, 2, ...),
//                EM from its clusters, stopping when BIC stops improving or, given a threshold,
//                as soon as BIC falls to it
//   auto         the default (SelectionMethod::kAuto): see SelectComponentCount
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/demo_set.h"
#include "core/direction_change.h"
#include "core/em.h"
#include "core/gaussian_mixture.h"

namespace hst::core {

enum class SelectionMethod { kAuto, kDirection, kAic, kBic, kCaic, kBicLambda, kIncremental };

// "auto", "direction", "aic", "bic", "caic", "bic-lambda", "incremental" (the CLI's --select)
const char* SelectionMethodName(SelectionMethod method);
std::optional<SelectionMethod> ParseSelectionMethod(const std::string& name);

// clang-format off
struct InformationCriteria {
  int free_parameters = 0;           // nu
  double aic = 0.0;
  double bic = 0.0;
  double caic = 0.0;
  double bic_lambda = 0.0;
};

// one K of a sweep
struct CriterionRow {
  int K = 0;
  double loglik = 0.0;               // total log-likelihood of the data under the fitted model
  double aic = 0.0;
  double bic = 0.0;
  double caic = 0.0;
  double bic_lambda = 0.0;
  int free_parameters = 0;           // nu
  int iterations = 0;                // EM iterations of the fit kept (the best of the restarts)
  bool converged = false;
  double seconds = 0.0;              // wall time of every fit at this K
};

// the K each criterion picks (0: not computed)
struct ChosenK {
  int aic = 0;
  int bic = 0;
  int caic = 0;
  int bic_lambda = 0;
};

struct CriterionSweep {
  std::vector<CriterionRow> table;   // K = 1, 2, ... in order
  ChosenK chosen;                    // argmin of each criterion over the table
  std::vector<GaussianMixture> models;  // the fitted model of each row (not for serialising)
  bool cancelled = false;            // the progress callback stopped it; the table is partial
  std::vector<std::string> notes;    // anything the user should know (capped kmax, failed fits)
  double seconds = 0.0;
};

struct IncrementalStep {
  int K = 0;
  double loglik = 0.0;
  double bic = 0.0;
  double seconds = 0.0;
};

struct IncrementalResult {
  int K = 0;                         // the chosen K (0: not run)
  std::vector<IncrementalStep> steps;  // every K tried, in order
  std::string stop_reason;           // "bic stopped improving", "bic reached the threshold",
                                     // "reached kmax", "cancelled"
  GaussianMixture model;             // the fitted model at K
  bool cancelled = false;
  double seconds = 0.0;
};

// what a progress callback hears: `done` of `total` values of K in stage "sweep" or "incremental"
struct SelectionProgress {
  std::string stage;
  int done = 0;
  int total = 0;
};
// return false to cancel; the strategies stop after the current K and report what they have
using SelectionProgressFn = std::function<bool(const SelectionProgress&)>;

struct SelectionOptions {
  SelectionMethod method = SelectionMethod::kAuto;
  int kmax = 0;                      // largest K tried; 0: automatic (max(10, 2 x direction K),
                                     // extended while the BIC minimum sits at the end, auto only)
  double lambda = 0.01;              // BIC_lambda's penalty scale
  EmOptions em;                      // settings of every EM fit; components, initial and
                                     // initial_labels are set per K; init kKMeans or kTimeBins
  int restarts = 3;                  // EM fits per K from k-means seeds em.seed, em.seed+1, ...;
                                     // the highest likelihood is kept (1 for kTimeBins)
  DirectionOptions direction;        // the direction estimate's settings
  std::optional<double> bic_threshold;  // incremental: stop as soon as BIC <= this
  bool all_strategies = true;        // run every strategy for the report, not only the chosen one
  SelectionProgressFn progress;      // optional
};

struct SelectionResult {
  int K = 0;                         // the chosen number of components
  SelectionMethod method = SelectionMethod::kAuto;
  std::string reason;                // one sentence saying why this K, for the user
  DirectionEstimate direction;       // K = 0 when not run
  CriterionSweep sweep;              // empty table when not run
  IncrementalResult incremental;     // K = 0 when not run
  bool cancelled = false;
  double seconds = 0.0;              // wall time of the whole selection
};
// clang-format on

// nu = (K-1) + K D + K D (D+1) / 2
int FreeParameters(int components, int dim);
// AIC, BIC, CAIC and BIC_lambda of a fit with total log-likelihood `loglik` on `points` points
InformationCriteria ComputeCriteria(double loglik, int components, int dim, int points, double lambda);

// EM fits for K = 1..kmax on data (N x D, rows = points), the criteria of each and their argmins
CriterionSweep SweepCriteria(const Eigen::Ref<const Eigen::MatrixXd>& data, const SelectionOptions& options);

// incremental k-means with a BIC stop on data (N x D)
IncrementalResult IncrementalKMeans(const Eigen::Ref<const Eigen::MatrixXd>& data, const SelectionOptions& options);

// The single entry point: demonstrations as matrices [input, channels...] (T_m x D each; the
// mixture is fitted on all their rows stacked, the direction estimate reads
// options.direction.spatial_columns). Runs what options.method needs (every strategy when
// all_strategies) and picks K:
//   direction / aic / bic / caic / bic-lambda / incremental: that strategy's K;
//   auto: the BIC sweep decides, the direction estimate cross-checks and breaks ties. K is the
//     BIC minimum, except that among the K whose BIC lies within 2 of the minimum (a difference
//     Kass & Raftery call "not worth more than a bare mention") the one nearest the direction
//     estimate is taken (the smaller on a tie). With kmax automatic the sweep first covers
//     max(10, 2 x direction K) and is extended by 5 while the minimum sits at its end (up to
//     N or 60). `reason` says which case applied and whether the two estimates agree.
// Throws InputError for bad data or options (no demonstrations, ragged columns, kmax < 1, ...).
SelectionResult SelectComponentCount(const std::vector<Eigen::MatrixXd>& demos, const SelectionOptions& options);
// the same for a DemoSet: demo matrices [input, channels...], and the direction estimate on the
// channels named x, y, z when options.direction.spatial_columns is empty (DirectionOptionsFor)
SelectionResult SelectComponentCount(const DemoSet& set, const SelectionOptions& options);

}  // namespace hst::core
