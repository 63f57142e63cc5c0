#include "core/model_selection.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/kmeans.h"

namespace hst::core {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Kass & Raftery: a BIC difference below 2 is "not worth more than a bare mention"
constexpr double kBicIndifference = 2.0;
// auto: how far an automatic sweep may extend itself, and by how much at a time
constexpr int kAutoKmaxCeiling = 60;
constexpr int kAutoKmaxStep = 5;
// incremental k-means without a kmax: a safety cap (it stops long before on real data)
constexpr int kIncrementalDefaultKmax = 50;

void CheckSelectionOptions(const SelectionOptions& o) {
  if (o.kmax < 0) throw InputError("kmax must be at least 1 (or 0 for automatic)");
  if (!(o.lambda >= 0.0) || !std::isfinite(o.lambda)) throw InputError("lambda must be a finite number >= 0");
  if (o.restarts < 1) throw InputError("restarts must be at least 1");
  if (o.em.init != EmInit::kKMeans && o.em.init != EmInit::kTimeBins)
    throw InputError("model selection starts every K from k-means or time bins, not from given parameters");
}

// report progress; false when the user cancelled
bool Report(const SelectionOptions& o, const char* stage, int done, int total) {
  return !o.progress || o.progress(SelectionProgress{stage, done, total});
}

// the best of options.restarts EM fits with K components (highest likelihood, first on a tie)
EmResult FitAtK(const Eigen::Ref<const Eigen::MatrixXd>& data, int k, const SelectionOptions& o, double* seconds) {
  const Clock::time_point start = Clock::now();
  EmOptions em = o.em;
  em.components = k;
  const int runs = (em.init == EmInit::kTimeBins || k == 1) ? 1 : o.restarts;
  EmResult best;
  for (int r = 0; r < runs; ++r) {
    em.seed = o.em.seed + static_cast<std::uint64_t>(r);
    EmResult fit = FitGaussianMixture(data, em);
    if (r == 0 || fit.loglik > best.loglik) best = std::move(fit);
  }
  *seconds = SecondsSince(start);
  return best;
}

// argmin over the table of one criterion (the smaller K on a tie)
template <typename Field>
int ArgMin(const std::vector<CriterionRow>& table, Field field) {
  int best = 0;
  for (std::size_t i = 1; i < table.size(); ++i)
    if (field(table[i]) < field(table[best])) best = static_cast<int>(i);
  return table.empty() ? 0 : table[best].K;
}

void Choose(CriterionSweep& s) {
  s.chosen.aic = ArgMin(s.table, [](const CriterionRow& r) { return r.aic; });
  s.chosen.bic = ArgMin(s.table, [](const CriterionRow& r) { return r.bic; });
  s.chosen.caic = ArgMin(s.table, [](const CriterionRow& r) { return r.caic; });
  s.chosen.bic_lambda = ArgMin(s.table, [](const CriterionRow& r) { return r.bic_lambda; });
}

// append K = first..last to the sweep; false when cancelled or a fit failed
bool SweepRange(const Eigen::Ref<const Eigen::MatrixXd>& data, const SelectionOptions& o, int first, int last,
                CriterionSweep& s) {
  const Clock::time_point start = Clock::now();
  const int n = static_cast<int>(data.rows());
  const int d = static_cast<int>(data.cols());
  bool ok = true;
  for (int k = first; k <= last; ++k) {
    double seconds = 0.0;
    EmResult fit;
    try {
      fit = FitAtK(data, k, o, &seconds);
    } catch (const InputError& e) {
      if (k == 1) throw;
      s.notes.push_back("the sweep stopped at K=" + std::to_string(k) + ": " + e.what());
      ok = false;
      break;
    }
    const InformationCriteria c = ComputeCriteria(fit.loglik, k, d, n, o.lambda);
    CriterionRow row;
    row.K = k;
    row.loglik = fit.loglik;
    row.aic = c.aic;
    row.bic = c.bic;
    row.caic = c.caic;
    row.bic_lambda = c.bic_lambda;
    row.free_parameters = c.free_parameters;
    row.iterations = fit.iterations;
    row.converged = fit.converged;
    row.seconds = seconds;
    s.table.push_back(row);
    s.models.push_back(std::move(fit.model));
    if (!Report(o, "sweep", k, last)) {
      s.cancelled = true;
      ok = false;
      break;
    }
  }
  Choose(s);
  s.seconds += SecondsSince(start);
  return ok;
}

Eigen::MatrixXd Stack(const std::vector<Eigen::MatrixXd>& demos) {
  if (demos.empty()) throw InputError("model selection needs at least one demonstration");
  const Eigen::Index d = demos[0].cols();
  Eigen::Index n = 0;
  for (std::size_t m = 0; m < demos.size(); ++m) {
    if (demos[m].cols() != d)
      throw InputError("demonstration " + std::to_string(m + 1) + " has " + std::to_string(demos[m].cols()) +
                       " columns, the first has " + std::to_string(d));
    n += demos[m].rows();
  }
  Eigen::MatrixXd all(n, d);
  Eigen::Index row = 0;
  for (const Eigen::MatrixXd& demo : demos) {
    all.middleRows(row, demo.rows()) = demo;
    row += demo.rows();
  }
  return all;
}

// the auto rule (see SelectComponentCount in the header)
void ChooseAuto(SelectionResult& r) {
  const std::vector<CriterionRow>& table = r.sweep.table;
  const int k_bic = r.sweep.chosen.bic;
  double bic_min = std::numeric_limits<double>::infinity();
  for (const CriterionRow& row : table) bic_min = std::min(bic_min, row.bic);
  const int k_dir = r.direction.K;
  if (k_dir == 0) {
    r.K = k_bic;
    r.reason = "BIC minimum at K=" + std::to_string(k_bic) + " (no direction estimate to cross-check)";
    return;
  }
  int pick = k_bic;
  for (const CriterionRow& row : table) {
    if (row.bic > bic_min + kBicIndifference) continue;
    const int gap = std::abs(row.K - k_dir), best_gap = std::abs(pick - k_dir);
    if (gap < best_gap || (gap == best_gap && row.K < pick)) pick = row.K;
  }
  r.K = pick;
  const std::string dir = "the direction estimate (K=" + std::to_string(k_dir) + ")";
  if (pick == k_bic && k_dir == k_bic)
    r.reason = "BIC minimum at K=" + std::to_string(k_bic) + "; " + dir + " agrees";
  else if (pick == k_bic)
    r.reason = "BIC minimum at K=" + std::to_string(k_bic) + "; " + dir +
               " differs and no K within 2 of the minimum BIC is nearer to it";
  else
    r.reason = "K=" + std::to_string(pick) + " is within 2 of the BIC minimum (K=" + std::to_string(k_bic) +
               ") and nearest " + dir;
}

}  // namespace

const char* SelectionMethodName(SelectionMethod method) {
  switch (method) {
    case SelectionMethod::kAuto: return "auto";
    case SelectionMethod::kDirection: return "direction";
    case SelectionMethod::kAic: return "aic";
    case SelectionMethod::kBic: return "bic";
    case SelectionMethod::kCaic: return "caic";
    case SelectionMethod::kBicLambda: return "bic-lambda";
    case SelectionMethod::kIncremental: return "incremental";
  }
  return "?";
}

std::optional<SelectionMethod> ParseSelectionMethod(const std::string& name) {
  for (const SelectionMethod m : {SelectionMethod::kAuto, SelectionMethod::kDirection, SelectionMethod::kAic,
                                  SelectionMethod::kBic, SelectionMethod::kCaic, SelectionMethod::kBicLambda,
                                  SelectionMethod::kIncremental})
    if (name == SelectionMethodName(m)) return m;
  return std::nullopt;
}

int FreeParameters(int components, int dim) {
  return (components - 1) + components * dim + components * dim * (dim + 1) / 2;
}

InformationCriteria ComputeCriteria(double loglik, int components, int dim, int points, double lambda) {
  HST_ASSERT(points > 0 && components > 0 && dim > 0 && "criteria need a fitted model");
  InformationCriteria c;
  c.free_parameters = FreeParameters(components, dim);
  const double nu = c.free_parameters;
  const double log_n = std::log(static_cast<double>(points));
  c.aic = -2.0 * loglik + 2.0 * nu;
  c.bic = -2.0 * loglik + nu * log_n;
  c.caic = -2.0 * loglik + nu * (log_n + 1.0);
  c.bic_lambda = -2.0 * loglik + lambda * nu * log_n;
  return c;
}

CriterionSweep SweepCriteria(const Eigen::Ref<const Eigen::MatrixXd>& data, const SelectionOptions& options) {
  CheckSelectionOptions(options);
  CriterionSweep s;
  int kmax = options.kmax > 0 ? options.kmax : 10;
  if (kmax > data.rows()) {
    s.notes.push_back("kmax " + std::to_string(kmax) + " capped at the " + std::to_string(data.rows()) +
                      " data points");
    kmax = static_cast<int>(data.rows());
  }
  SweepRange(data, options, 1, kmax, s);
  return s;
}

IncrementalResult IncrementalKMeans(const Eigen::Ref<const Eigen::MatrixXd>& data, const SelectionOptions& options) {
  CheckSelectionOptions(options);
  const Clock::time_point start = Clock::now();
  const int n = static_cast<int>(data.rows());
  const int d = static_cast<int>(data.cols());
  const int kmax = std::min(n, options.kmax > 0 ? options.kmax : kIncrementalDefaultKmax);
  if (n < 1) throw InputError("no data points");

  IncrementalResult r;
  Eigen::MatrixXd centres = data.colwise().mean();
  GaussianMixture previous;
  double previous_bic = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= kmax; ++k) {
    const Clock::time_point step_start = Clock::now();
    // one more centre by the k-means++ rule, then Lloyd from all of them
    if (k > 1) centres = AddKMeansPlusPlusCentre(data, centres, options.em.seed + static_cast<std::uint64_t>(k));
    const KMeansResult clusters = KMeansFrom(data, centres, KMeansOptions{});
    centres = clusters.centres;
    EmOptions em = options.em;
    em.components = k;
    em.init = EmInit::kLabels;
    em.initial_labels = clusters.labels;
    EmResult fit = FitGaussianMixture(data, em);
    const double bic = ComputeCriteria(fit.loglik, k, d, n, options.lambda).bic;
    r.steps.push_back({k, fit.loglik, bic, SecondsSince(step_start)});

    if (options.bic_threshold && bic <= *options.bic_threshold) {
      r.K = k;
      r.model = std::move(fit.model);
      r.stop_reason = "bic reached the threshold";
      break;
    }
    if (k > 1 && bic >= previous_bic) {
      r.K = k - 1;
      r.model = std::move(previous);
      r.stop_reason = "bic stopped improving";
      break;
    }
    previous_bic = bic;
    previous = std::move(fit.model);
    if (k == kmax) {
      r.K = k;
      r.model = std::move(previous);
      r.stop_reason = "reached kmax";
      break;
    }
    if (!Report(options, "incremental", k, kmax)) {
      r.K = k;
      r.model = std::move(previous);
      r.cancelled = true;
      r.stop_reason = "cancelled";
      break;
    }
  }
  r.seconds = SecondsSince(start);
  return r;
}

SelectionResult SelectComponentCount(const std::vector<Eigen::MatrixXd>& demos, const SelectionOptions& options) {
  const Clock::time_point start = Clock::now();
  CheckSelectionOptions(options);
  const Eigen::MatrixXd data = Stack(demos);
  if (data.rows() < 1) throw InputError("the demonstrations hold no samples");
  const SelectionMethod method = options.method;
  const bool all = options.all_strategies;
  const bool by_criterion = method == SelectionMethod::kAic || method == SelectionMethod::kBic ||
                            method == SelectionMethod::kCaic || method == SelectionMethod::kBicLambda;

  SelectionResult r;
  r.method = method;
  if (all || method == SelectionMethod::kAuto || method == SelectionMethod::kDirection) {
    try {
      r.direction = EstimateComponentsByDirection(demos, options.direction);
    } catch (const InputError&) {
      // no position columns to look at: only fatal when it was asked for
      if (method == SelectionMethod::kDirection) throw;
      r.direction = DirectionEstimate{};
      r.direction.K = 0;
    }
  } else {
    r.direction.K = 0;
  }

  if (all || method == SelectionMethod::kAuto || by_criterion) {
    const int n = static_cast<int>(data.rows());
    const bool automatic = options.kmax == 0;
    int kmax = automatic ? std::max(10, 2 * r.direction.K) : options.kmax;
    if (kmax > n) {
      r.sweep.notes.push_back("kmax " + std::to_string(kmax) + " capped at the " + std::to_string(n) + " data points");
      kmax = n;
    }
    bool ok = SweepRange(data, options, 1, kmax, r.sweep);
    // an automatic range grows while the BIC minimum sits at its end
    const int ceiling = std::min(n, kAutoKmaxCeiling);
    while (ok && automatic && method == SelectionMethod::kAuto && r.sweep.chosen.bic == kmax && kmax < ceiling) {
      const int next = std::min(ceiling, kmax + kAutoKmaxStep);
      ok = SweepRange(data, options, kmax + 1, next, r.sweep);
      kmax = next;
    }
    if (r.sweep.chosen.bic == kmax && kmax == static_cast<int>(r.sweep.table.size()) && !r.sweep.cancelled)
      r.sweep.notes.push_back("the BIC minimum lies at the end of the range K=1.." + std::to_string(kmax) +
                              "; a larger kmax may find a lower one");
    r.cancelled = r.sweep.cancelled;
  }

  if (!r.cancelled && (all || method == SelectionMethod::kIncremental)) {
    r.incremental = IncrementalKMeans(data, options);
    r.cancelled = r.incremental.cancelled;
  }

  switch (method) {
    case SelectionMethod::kAuto: ChooseAuto(r); break;
    case SelectionMethod::kDirection:
      r.K = r.direction.K;
      r.reason = "direction changes: mean " + std::to_string(r.direction.mean) + " segments per demonstration";
      break;
    case SelectionMethod::kAic:
      r.K = r.sweep.chosen.aic;
      r.reason = "AIC minimum over K=1.." + std::to_string(r.sweep.table.size());
      break;
    case SelectionMethod::kBic:
      r.K = r.sweep.chosen.bic;
      r.reason = "BIC minimum over K=1.." + std::to_string(r.sweep.table.size());
      break;
    case SelectionMethod::kCaic:
      r.K = r.sweep.chosen.caic;
      r.reason = "CAIC minimum over K=1.." + std::to_string(r.sweep.table.size());
      break;
    case SelectionMethod::kBicLambda:
      r.K = r.sweep.chosen.bic_lambda;
      r.reason = "BIC_lambda minimum (lambda " + std::to_string(options.lambda) + ") over K=1.." +
                 std::to_string(r.sweep.table.size());
      break;
    case SelectionMethod::kIncremental:
      r.K = r.incremental.K;
      r.reason = "incremental k-means: " + r.incremental.stop_reason;
      break;
  }
  if (r.cancelled) r.reason += " (cancelled: from the values of K done so far)";
  r.seconds = SecondsSince(start);
  return r;
}

SelectionResult SelectComponentCount(const DemoSet& set, const SelectionOptions& options) {
  SelectionOptions o = options;
  o.direction = DirectionOptionsFor(set, options.direction);
  return SelectComponentCount(DemoMatrices(set), o);
}

}  // namespace hst::core
