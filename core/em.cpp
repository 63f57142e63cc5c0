#include "core/em.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/kmeans.h"
#include "core/mixture_pass.h"

namespace hst::core {

namespace {

using Clock = std::chrono::steady_clock;

// scikit-learn's guard against empty components: n_k = sum_n r_nk + 10 eps
constexpr double kCountGuard = 10.0 * std::numeric_limits<double>::epsilon();
// a mean that moved by more than this many standard deviations gets its covariance recomputed
// about the new mean (the one-pass moments would lose digits to cancellation)
constexpr double kMaxShiftRatio2 = 1e3;
// covariances conditioned worse than this are treated as collapsed (see PassParameters::Set)
constexpr double kSingularRatio = 1e-13;
constexpr double kScoring = -1.0;  // the reg argument of PassParameters::Set when scoring
// values whose squares could overflow cannot be scored
constexpr double kMaxMagnitude = 1e150;

// doubles on a 64-byte boundary (the pass keeps vector accumulators in its scratch)
class AlignedDoubles {
 public:
  void Resize(std::size_t n) {
    storage_.assign(n + 8, 0.0);
    const auto address = reinterpret_cast<std::uintptr_t>(storage_.data());
    offset_ = ((64 - address % 64) % 64) / sizeof(double);
  }
  double* data() { return storage_.data() + offset_; }
  const double* data() const { return storage_.data() + offset_; }

 private:
  std::vector<double> storage_;
  std::size_t offset_ = 0;
};

// the data in the pass's tiled layout, padded to whole vectors with copies of the last point
// (finite values) that the mask excludes
struct PassData {
  int n = 0;
  int d = 0;
  int padded = 0;
  AlignedDoubles values;
  AlignedDoubles mask;

  explicit PassData(const Eigen::Ref<const Eigen::MatrixXd>& data)
      : n(static_cast<int>(data.rows())), d(static_cast<int>(data.cols())) {
    padded = (n + kMixturePassMaxLanes - 1) / kMixturePassMaxLanes * kMixturePassMaxLanes;
    const int tiles = (padded + kMixturePassTile - 1) / kMixturePassTile;
    values.Resize(MixturePassOffset(d, tiles * kMixturePassTile, 0));
    mask.Resize(padded);
    for (int i = 0; i < d; ++i)
      for (int p = 0; p < padded; ++p) values.data()[MixturePassOffset(d, p, i)] = data(p < n ? p : n - 1, i);
    for (int p = 0; p < padded; ++p) mask.data()[p] = p < n ? 1.0 : 0.0;
  }
};

// the mixture as the pass reads it: Cholesky factors and log-normalisers
struct PassParameters {
  int k = 0;
  int d = 0;
  std::vector<double> log_const, means, lower, inv_diag;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> factors;  // kept: refactoring reuses their storage

  PassParameters(int components, int dim) : k(components), d(dim), factors(components, Eigen::LLT<Eigen::MatrixXd>(dim)) {
    log_const.resize(k);
    means.resize(static_cast<std::size_t>(k) * d);
    lower.assign(static_cast<std::size_t>(k) * d * d, 0.0);
    inv_diag.resize(static_cast<std::size_t>(k) * d);
  }

  // factor every covariance; the first component that cannot be used, or -1. While fitting
  // (reg >= 0), numerically singular counts as unusable too (a pivot^2 below 1e-13 of the
  // largest variance: its density would have no correct digits) unless reg put the pivots there
  // on purpose, which it can only when reg itself is above that rounding level (a reg of 1e-6 on
  // data of scale 1e6 is not); scoring a given model (reg < 0) accepts every positive pivot.
  int Set(const GaussianMixture& m, double reg) {
    const double log_2pi = std::log(2.0 * std::numbers::pi);
    for (int c = 0; c < k; ++c) {
      const Eigen::MatrixXd& cov = m.covariances[c];
      if (!cov.allFinite() || !m.means.row(c).allFinite() || !(m.weights(c) >= 0.0)) return c;
      Eigen::LLT<Eigen::MatrixXd>& llt = factors[c];
      llt.compute(cov);
      if (llt.info() != Eigen::Success) return c;
      const Eigen::MatrixXd& l = llt.matrixLLT();  // L in the lower triangle
      double log_det = 0.0, min_pivot2 = std::numeric_limits<double>::infinity();
      for (int i = 0; i < d; ++i) {
        const double pivot = l(i, i);
        if (!(pivot > 0.0) || !std::isfinite(pivot)) return c;
        log_det += 2.0 * std::log(pivot);
        min_pivot2 = std::min(min_pivot2, pivot * pivot);
      }
      const double singular_below = kSingularRatio * cov.diagonal().maxCoeff();
      const bool reg_holds_pivots = reg >= singular_below && min_pivot2 >= 0.5 * reg;
      if (reg >= 0.0 && min_pivot2 < singular_below && !reg_holds_pivots) return c;
      log_const[c] = std::log(m.weights(c)) - 0.5 * (d * log_2pi + log_det);
      if (!std::isfinite(log_det) || std::isnan(log_const[c])) return c;
      for (int i = 0; i < d; ++i) {
        means[c * d + i] = m.means(c, i);
        inv_diag[c * d + i] = 1.0 / l(i, i);
        for (int j = 0; j <= i; ++j) lower[(static_cast<std::size_t>(c) * d + i) * d + j] = l(i, j);
      }
    }
    return -1;
  }
};

// buffers of one pass, allocated once per fit
struct PassWorkspace {
  AlignedDoubles scratch;
  std::vector<double> point_loglik, resp_sum, first, second;

  PassWorkspace(int k, int d, int padded) {
    scratch.Resize(MixturePassScratchSize(d, k));
    point_loglik.resize(padded);
    resp_sum.resize(k);
    first.resize(static_cast<std::size_t>(k) * d);
    second.resize(static_cast<std::size_t>(k) * d * d);
  }
};

// one pass; moments about `shifts` when given, per-point log-likelihoods always
double RunPass(const PassData& x, const PassParameters& p, const double* shifts, PassWorkspace& w,
               double* resp = nullptr) {
  MixturePassInput in;
  in.dim = x.d;
  in.components = p.k;
  in.points = x.padded;
  in.data = x.values.data();
  in.mask = x.mask.data();
  in.log_const = p.log_const.data();
  in.means = p.means.data();
  in.lower = p.lower.data();
  in.inv_diag = p.inv_diag.data();
  in.shifts = shifts;
  MixturePassOutput out;
  out.point_loglik = w.point_loglik.data();
  out.resp = resp;
  out.resp_sum = w.resp_sum.data();
  out.first = w.first.data();
  out.second = w.second.data();
  out.scratch = w.scratch.data();
  BestMixturePass()(in, out);
  return out.loglik;
}

void CheckData(const Eigen::Ref<const Eigen::MatrixXd>& data) {
  if (data.rows() < 1) throw InputError("no data points");
  if (data.cols() < 1) throw InputError("the data has no channels");
  for (Eigen::Index j = 0; j < data.cols(); ++j)
    for (Eigen::Index i = 0; i < data.rows(); ++i) {
      const double v = data(i, j);
      if (!std::isfinite(v))
        throw InputError("data row " + std::to_string(i + 1) + ", column " + std::to_string(j + 1) +
                         ": not a finite number");
      if (std::abs(v) > kMaxMagnitude)
        throw InputError("data row " + std::to_string(i + 1) + ", column " + std::to_string(j + 1) +
                         ": magnitude above 1e150, rescale the data");
    }
}

// maximum-likelihood (biased) covariance of the rows
Eigen::MatrixXd DataCovariance(const Eigen::Ref<const Eigen::MatrixXd>& data) {
  const Eigen::MatrixXd centred = data.rowwise() - data.colwise().mean();
  return centred.transpose() * centred / static_cast<double>(data.rows());
}

void CheckFitInput(const Eigen::Ref<const Eigen::MatrixXd>& data, const EmOptions& o) {
  CheckData(data);
  const auto n = data.rows();
  if (o.components < 1) throw InputError("the number of components must be at least 1, got " + std::to_string(o.components));
  if (o.components > n)
    throw InputError(std::to_string(n) + " data points cannot support " + std::to_string(o.components) +
                     " components; use at most " + std::to_string(n) + " components or more data");
  if (!(o.reg >= 0.0) || !std::isfinite(o.reg)) throw InputError("reg must be a finite number >= 0");
  if (!(o.tol >= 0.0) || !std::isfinite(o.tol)) throw InputError("tol must be a finite number >= 0");
  if (o.max_iter < 0) throw InputError("max_iter must be >= 0");
  if (o.init == EmInit::kGiven) {
    CheckMixture(o.initial, static_cast<int>(data.cols()));
    if (o.initial.K() != o.components)
      throw InputError("the initial mixture has " + std::to_string(o.initial.K()) + " components, " +
                       std::to_string(o.components) + " were asked for");
  }
  if (o.init == EmInit::kLabels) {
    if (o.initial_labels.size() != n)
      throw InputError("the initial labels number " + std::to_string(o.initial_labels.size()) + ", the data has " +
                       std::to_string(n) + " points");
    if (o.initial_labels.minCoeff() < 0 || o.initial_labels.maxCoeff() >= o.components)
      throw InputError("initial labels must lie in 0.." + std::to_string(o.components - 1));
  }
  if (o.reg == 0.0) {
    // without regularisation a singular data covariance makes every covariance singular
    const Eigen::MatrixXd cov = DataCovariance(data);
    for (Eigen::Index j = 0; j < cov.rows(); ++j)
      if (!(cov(j, j) > 0.0))
        throw InputError("column " + std::to_string(j + 1) +
                         " of the data is constant: with reg = 0 no covariance can be factored; use reg > 0");
    Eigen::LLT<Eigen::MatrixXd> llt(cov);
    if (llt.info() != Eigen::Success)
      throw InputError("the data's covariance is singular (linearly dependent channels): use reg > 0");
  }
}

GaussianMixture InitialMixture(const Eigen::Ref<const Eigen::MatrixXd>& data, const EmOptions& o,
                               std::vector<std::string>& warnings) {
  switch (o.init) {
    case EmInit::kGiven: return o.initial;
    case EmInit::kTimeBins: {
      const Eigen::VectorXi labels = EqualTimeBinLabels(data, o.components);
      return MixtureFromLabels(data, labels, o.components, o.reg, Eigen::MatrixXd());
    }
    case EmInit::kLabels:
      return MixtureFromLabels(data, o.initial_labels, o.components, o.reg, Eigen::MatrixXd());
    case EmInit::kKMeans: break;
  }
  KMeansOptions km;
  km.clusters = o.components;
  km.seed = o.seed;
  km.restarts = o.kmeans_restarts;
  const KMeansResult clusters = KMeans(data, km);
  const int empty = static_cast<int>((clusters.counts.array() == 0).count());
  if (empty > 0)
    warnings.push_back("k-means left " + std::to_string(empty) +
                       " cluster(s) empty (fewer distinct points than components); they start at a duplicate centre");
  return MixtureFromLabels(data, clusters.labels, o.components, o.reg, clusters.centres);
}

// the M-step from the pass's moments about `shifts` (the means the E-step used), in
// scikit-learn's form; returns false when a mean moved so far that the covariance must be
// recomputed about the new means
bool MStep(const PassWorkspace& w, const std::vector<double>& shifts, double reg, GaussianMixture& m) {
  const int k = m.K();
  const int d = m.D();
  bool accurate = true;
  double total = 0.0;
  // plain loops into the model's own storage: no allocation per iteration
  for (int c = 0; c < k; ++c) {
    const double rsum = w.resp_sum[c];
    const double nk = rsum + kCountGuard;
    const double* shift = shifts.data() + static_cast<std::size_t>(c) * d;
    const double* first = w.first.data() + static_cast<std::size_t>(c) * d;
    const double* second = w.second.data() + static_cast<std::size_t>(c) * d * d;
    Eigen::MatrixXd& cov = m.covariances[c];
    // mean - shift, exactly sum r x / n_k - shift with n_k including the guard
    for (int i = 0; i < d; ++i) m.means(c, i) = (first[i] - kCountGuard * shift[i]) / nk;
    for (int i = 0; i < d; ++i) {
      const double di = m.means(c, i);
      for (int j = 0; j <= i; ++j) {
        const double dj = m.means(c, j);
        const double v = (second[i * d + j] - di * first[j] - first[i] * dj + rsum * di * dj) / nk;
        cov(i, j) = v;
        cov(j, i) = v;
      }
      if (di * di > kMaxShiftRatio2 * std::abs(cov(i, i))) accurate = false;
    }
    for (int i = 0; i < d; ++i) {
      cov(i, i) += reg;
      m.means(c, i) += shift[i];
    }
    m.weights(c) = nk;
    total += nk;
  }
  m.weights /= total;
  return accurate;
}

}  // namespace

void CheckMixture(const GaussianMixture& m, int dim) {
  const int k = m.K();
  if (k < 1) throw InputError("the mixture has no components");
  if (m.means.rows() != k || m.means.cols() != dim)
    throw InputError("the mixture's means are " + std::to_string(m.means.rows()) + " x " +
                     std::to_string(m.means.cols()) + ", expected " + std::to_string(k) + " x " + std::to_string(dim));
  if (static_cast<int>(m.covariances.size()) != k)
    throw InputError("the mixture has " + std::to_string(m.covariances.size()) + " covariances for " +
                     std::to_string(k) + " weights");
  if (!m.weights.allFinite() || !m.means.allFinite()) throw InputError("the mixture holds non-finite weights or means");
  if ((m.weights.array() < 0.0).any()) throw InputError("the mixture has a negative weight");
  if (std::abs(m.weights.sum() - 1.0) > 1e-6)
    throw InputError("the mixture's weights sum to " + std::to_string(m.weights.sum()) + ", not 1");
  for (int c = 0; c < k; ++c) {
    const Eigen::MatrixXd& s = m.covariances[c];
    const std::string which = "covariance " + std::to_string(c + 1);
    if (s.rows() != dim || s.cols() != dim)
      throw InputError(which + " is " + std::to_string(s.rows()) + " x " + std::to_string(s.cols()) + ", expected " +
                       std::to_string(dim) + " x " + std::to_string(dim));
    if (!s.allFinite()) throw InputError(which + " holds non-finite numbers");
    if ((s - s.transpose()).cwiseAbs().maxCoeff() > 1e-8 * s.cwiseAbs().maxCoeff())
      throw InputError(which + " is not symmetric");
    Eigen::LLT<Eigen::MatrixXd> llt(s);
    if (llt.info() != Eigen::Success || !(llt.matrixL().toDenseMatrix().diagonal().array() > 0.0).all())
      throw InputError(which + " is not positive-definite");
  }
}

GaussianMixture MixtureFromLabels(const Eigen::Ref<const Eigen::MatrixXd>& data, const Eigen::VectorXi& labels,
                                  int components, double reg, const Eigen::MatrixXd& fallback_means) {
  const int n = static_cast<int>(data.rows());
  const int d = static_cast<int>(data.cols());
  HST_ASSERT(labels.size() == n && "one label per data row");
  GaussianMixture m;
  m.weights = Eigen::VectorXd::Zero(components);
  m.means = Eigen::MatrixXd::Zero(components, d);
  m.covariances.assign(components, Eigen::MatrixXd::Zero(d, d));
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(components);
  for (int i = 0; i < n; ++i) {
    HST_ASSERT(labels(i) >= 0 && labels(i) < components && "labels must be 0..K-1");
    counts(labels(i)) += 1.0;
    m.means.row(labels(i)) += data.row(i);
  }
  for (int c = 0; c < components; ++c) m.means.row(c) /= counts(c) + kCountGuard;
  for (int i = 0; i < n; ++i) {
    const Eigen::RowVectorXd diff = data.row(i) - m.means.row(labels(i));
    m.covariances[labels(i)] += diff.transpose() * diff;
  }
  Eigen::MatrixXd spread;
  for (int c = 0; c < components; ++c) {
    if (counts(c) > 0) {
      m.covariances[c] /= counts(c) + kCountGuard;
    } else {
      // an empty group: somewhere sensible, as wide as the data, with no weight to speak of
      if (spread.size() == 0) spread = DataCovariance(data);
      if (fallback_means.rows() > c)
        m.means.row(c) = fallback_means.row(c);
      else
        m.means.row(c) = data.colwise().mean();
      m.covariances[c] = spread;
    }
    m.covariances[c].diagonal().array() += reg;
    m.weights(c) = (counts(c) + kCountGuard) / n;
  }
  return m;
}

EmResult FitGaussianMixture(const Eigen::Ref<const Eigen::MatrixXd>& data, const EmOptions& options) {
  const Clock::time_point start = Clock::now();
  CheckFitInput(data, options);
  const int n = static_cast<int>(data.rows());
  const int d = static_cast<int>(data.cols());
  const int k = options.components;

  EmResult result;
  result.instruction_set = MixturePassIsaName(BestMixturePassIsa());
  GaussianMixture model = InitialMixture(data, options, result.warnings);

  const PassData x(data);
  PassParameters params(k, d);
  PassWorkspace work(k, d, x.padded);
  bool have_point_loglik = false;
  Eigen::MatrixXd restart_covariance;

  // factor the model; a component that cannot be factored restarts at the worst-explained point
  // not used yet with the data's covariance
  const int max_reseeds = 10 * k;
  std::vector<char> used(n, 0);
  auto factor = [&](int iteration) {
    for (int bad = params.Set(model, options.reg); bad >= 0; bad = params.Set(model, options.reg)) {
      if (++result.reseeds > max_reseeds)
        throw InputError("EM could not keep the components non-degenerate (" + std::to_string(result.reseeds - 1) +
                         " restarts); use a larger reg or fewer components");
      // worst explained: lowest log-likelihood in the last E-step, else farthest from every mean
      int worst = -1;
      double worst_score = -std::numeric_limits<double>::infinity();
      for (int i = 0; i < n; ++i) {
        if (used[i]) continue;
        const double score = have_point_loglik
                                 ? -work.point_loglik[i]
                                 : (model.means.rowwise() - data.row(i)).rowwise().squaredNorm().minCoeff();
        if (worst < 0 || score > worst_score) {
          worst = i;
          worst_score = score;
        }
      }
      if (worst < 0) worst = 0;
      used[worst] = 1;
      if (restart_covariance.size() == 0) {
        restart_covariance = DataCovariance(data);
        restart_covariance.diagonal().array() += options.reg;
      }
      model.means.row(bad) = data.row(worst);
      model.covariances[bad] = restart_covariance;
      model.weights(bad) = 1.0 / n;
      model.weights /= model.weights.sum();
      result.warnings.push_back("component " + std::to_string(bad + 1) + " collapsed at iteration " +
                                std::to_string(iteration) + " and was restarted at data row " +
                                std::to_string(worst + 1));
    }
  };
  factor(0);

  std::vector<double> shifts(static_cast<std::size_t>(k) * d);
  GaussianMixture next = model;  // the M-step writes here; swapped with the model every iteration
  result.history.reserve(static_cast<std::size_t>(std::min(options.max_iter, 10000)));
  double previous = -std::numeric_limits<double>::infinity();
  for (int iter = 1; iter <= options.max_iter; ++iter) {
    // E-step with the moments about the current means, then the M-step
    shifts = params.means;
    const double loglik = RunPass(x, params, shifts.data(), work);
    have_point_loglik = true;
    result.history.push_back(loglik / n);
    if (!MStep(work, shifts, options.reg, next)) {
      // a mean moved far: same responsibilities, moments about the new means
      for (int c = 0; c < k; ++c)
        for (int i = 0; i < d; ++i) shifts[c * d + i] = next.means(c, i);
      RunPass(x, params, shifts.data(), work);
      MStep(work, shifts, options.reg, next);
    }
    std::swap(model, next);
    std::fill(used.begin(), used.end(), 0);
    factor(iter);
    result.iterations = iter;
    const double change = result.history.back() - previous;
    previous = result.history.back();
    if (std::abs(change) < options.tol) {
      result.converged = true;
      break;
    }
  }

  result.loglik = RunPass(x, params, nullptr, work);
  result.loglik_mean = result.loglik / n;
  result.model = std::move(model);
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

LogLikelihood EvaluateLogLikelihood(const GaussianMixture& model, const Eigen::Ref<const Eigen::MatrixXd>& data) {
  const Eigen::VectorXd per_point = PointLogLikelihoods(model, data);
  LogLikelihood out;
  out.total = per_point.sum();
  out.points = static_cast<int>(per_point.size());
  out.mean = out.total / out.points;
  return out;
}

Eigen::VectorXd PointLogLikelihoods(const GaussianMixture& model, const Eigen::Ref<const Eigen::MatrixXd>& data) {
  CheckData(data);
  CheckMixture(model, static_cast<int>(data.cols()));
  const PassData x(data);
  PassParameters params(model.K(), x.d);
  HST_ASSERT(params.Set(model, kScoring) < 0 && "CheckMixture accepted a mixture that cannot be factored");
  PassWorkspace work(model.K(), x.d, x.padded);
  RunPass(x, params, nullptr, work);
  return Eigen::Map<const Eigen::VectorXd>(work.point_loglik.data(), x.n);
}

Eigen::MatrixXd Responsibilities(const GaussianMixture& model, const Eigen::Ref<const Eigen::MatrixXd>& data) {
  CheckData(data);
  CheckMixture(model, static_cast<int>(data.cols()));
  const PassData x(data);
  PassParameters params(model.K(), x.d);
  HST_ASSERT(params.Set(model, kScoring) < 0 && "CheckMixture accepted a mixture that cannot be factored");
  PassWorkspace work(model.K(), x.d, x.padded);
  std::vector<double> resp(static_cast<std::size_t>(model.K()) * x.padded);
  RunPass(x, params, nullptr, work, resp.data());
  const Eigen::Map<const Eigen::MatrixXd> by_component(resp.data(), x.padded, model.K());
  return by_component.topRows(x.n);
}

}  // namespace hst::core
