#include "core/hmm.h"

#include "core/error.h"
#include "core/gaussian.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace hst::core {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// below this a forward step's scaling sum is redone in the log domain (its reachable states all
// have densities this much smaller than the best state's)
constexpr double kTinyScale = 1e-280;
// exp() argument cap when a rescaled step boosts barely reachable states (e^709 overflows)
constexpr double kMaxExponent = 700.0;
// a state whose summed posterior is below this keeps its previous emission
constexpr double kEmptyState = 1e-10;

std::string Seq(int m) { return "sequence " + std::to_string(m); }

void CheckSequences(const std::vector<Eigen::MatrixXd>& sequences, int D, int min_samples) {
  if (sequences.empty()) throw InputError("HMM: no training sequence");
  for (int m = 0; m < static_cast<int>(sequences.size()); ++m) {
    const Eigen::MatrixXd& s = sequences[m];
    if (s.cols() != D)
      throw InputError("HMM: " + Seq(m) + " has " + std::to_string(s.cols()) + " channels, expected " +
                       std::to_string(D));
    if (s.rows() < std::max(1, min_samples))
      throw InputError("HMM: " + Seq(m) + " has " + std::to_string(s.rows()) + " samples, needs at least " +
                       std::to_string(std::max(1, min_samples)));
    if (!s.allFinite()) throw InputError("HMM: " + Seq(m) + " contains NaN or infinite values");
  }
}

// whether the topology allows i -> j
bool Allowed(const HmmOptions& o, int i, int j) {
  return o.topology == HmmTopology::kErgodic || (j >= i && j <= i + std::max(1, o.max_jump));
}

// all sequences side by side, and where each starts
struct Stacked {
  Eigen::MatrixXd X;         // samples as columns (the emission densities)         (D x N)
  Eigen::MatrixXd Xt;        // samples as rows, each channel contiguous (M-step)   (N x D)
  std::vector<int> offset;   // first column of each sequence, then N               (M + 1)
};

Stacked Stack(const std::vector<Eigen::MatrixXd>& sequences) {
  Stacked s;
  s.offset.push_back(0);
  for (const Eigen::MatrixXd& q : sequences) s.offset.push_back(s.offset.back() + static_cast<int>(q.rows()));
  s.Xt.resize(s.offset.back(), sequences.front().cols());
  for (size_t m = 0; m < sequences.size(); ++m) s.Xt.middleRows(s.offset[m], sequences[m].rows()) = sequences[m];
  s.X = s.Xt.transpose();
  return s;
}

// log N(x_n | mu_k, Sigma_k) of every sample into row k of log_b (K x N)
void LogEmissions(const GaussianMixture& states, const Eigen::MatrixXd& X, Eigen::MatrixXd* log_b,
                  Eigen::VectorXd* column, Eigen::MatrixXd* scratch) {
  const int K = static_cast<int>(states.means.rows());
  log_b->resize(K, X.cols());
  column->resize(X.cols());
  GaussianDensity density;
  for (int k = 0; k < K; ++k) {
    if (!density.Set(states.means.row(k).transpose(), states.covariances[k]))
      throw InputError("HMM: the covariance of state " + std::to_string(k) +
                       " is not positive-definite (a larger reg helps)");
    density.LogDensityColumns(X, *column, scratch);
    log_b->row(k) = column->transpose();
  }
}

// the scaled forward recursion over columns [o, o + T) of log_b. On return, for every column n:
//   b(:, n) = exp(log_b(:, n) - shift(n)), the shifted emissions the backward pass reuses
//   alpha(:, n) = pred ∘ b(:, n) / c(n), pred = initial (first sample) or A^T alpha(:, n - 1)
//   log p(x_n | past) = log c(n) + shift(n)
// Returns the sequence's log-likelihood. Raw loops: K is small and this runs once per sample.
double ScaledForward(const Eigen::MatrixXd& A, const Eigen::VectorXd& initial, const Eigen::MatrixXd& log_b, int o,
                     int T, Eigen::MatrixXd* b, Eigen::MatrixXd* alpha, Eigen::VectorXd* c, Eigen::VectorXd* shift,
                     int sequence) {
  const int K = static_cast<int>(A.rows());
  double loglik = 0.0;
  Eigen::VectorXd pred(K);
  for (int t = 0; t < T; ++t) {
    const int n = o + t;
    double* a_n = alpha->col(n).data();
    double* b_n = b->col(n).data();
    const double* lb = log_b.col(n).data();
    if (t == 0) {
      pred = initial;
    } else {
      const double* a_prev = alpha->col(n - 1).data();
      for (int j = 0; j < K; ++j) {
        const double* a_j = A.col(j).data();  // a_ij over i
        double s = 0.0;
        for (int i = 0; i < K; ++i) s += a_prev[i] * a_j[i];
        pred[j] = s;
      }
    }
    double sum = 0.0;
    for (int k = 0; k < K; ++k) sum += (a_n[k] = pred[k] * b_n[k]);
    if (!(sum > kTinyScale)) {
      // every reachable state is far below the best one: shift by the best reachable instead, and
      // give unreachable states no emission (they would only inflate the backward variable)
      double best = -kInf;
      for (int k = 0; k < K; ++k)
        if (pred[k] > 0.0) best = std::max(best, std::log(pred[k]) + lb[k]);
      if (!std::isfinite(best))
        throw InputError("HMM: sample " + std::to_string(t) + " of " + Seq(sequence) +
                         " has zero density under every reachable state");
      sum = 0.0;
      for (int k = 0; k < K; ++k) {
        b_n[k] = pred[k] > 0.0 ? std::exp(std::min(lb[k] - best, kMaxExponent)) : 0.0;
        sum += (a_n[k] = pred[k] * b_n[k]);
      }
      (*shift)[n] = best;
    }
    const double inv = 1.0 / sum;
    for (int k = 0; k < K; ++k) a_n[k] *= inv;
    (*c)[n] = sum;
    loglik += std::log(sum) + (*shift)[n];
  }
  return loglik;
}

// the backward pass of one sequence, each step normalised by its largest entry (so it can neither
// overflow nor underflow as a whole), and the posteriors it gives:
//   gamma(:, n) = alpha ∘ beta / z(n),  z(n) = sum alpha ∘ beta
//   w(:, n) = b(:, n) ∘ beta(:, n) / (c(n) z(n)), so that xi_{n-1}(i, j) = alpha(i, n-1) a_ij w(j, n)
// w's first column of the sequence is 0 (no transition into it)
void ScaledBackward(const Eigen::MatrixXd& A, const Eigen::MatrixXd& b, const Eigen::MatrixXd& alpha,
                    const Eigen::VectorXd& c, int o, int T, Eigen::MatrixXd* gamma, Eigen::MatrixXd* w,
                    int sequence) {
  const int K = static_cast<int>(A.rows());
  Eigen::VectorXd beta = Eigen::VectorXd::Ones(K);
  Eigen::VectorXd next(K);
  for (int t = T - 1; t >= 0; --t) {
    const int n = o + t;
    const double* a_n = alpha.col(n).data();
    double z = 0.0;
    for (int k = 0; k < K; ++k) z += a_n[k] * beta[k];
    if (!(z > 0.0) || !std::isfinite(z))
      throw InputError("HMM: the backward pass underflowed at sample " + std::to_string(t) + " of " + Seq(sequence) +
                       "; the model cannot explain it (more states, a larger reg or the ergodic topology may)");
    double* g = gamma->col(n).data();
    for (int k = 0; k < K; ++k) g[k] = a_n[k] * beta[k] / z;
    double* w_n = w->col(n).data();
    if (t == 0) {
      for (int k = 0; k < K; ++k) w_n[k] = 0.0;
      break;
    }
    const double* b_n = b.col(n).data();
    const double scale = 1.0 / (c[n] * z);
    for (int k = 0; k < K; ++k) w_n[k] = b_n[k] * beta[k] * scale;
    // beta(:, n-1) = A w(:, n), normalised by its largest entry
    double top = 0.0;
    for (int i = 0; i < K; ++i) {
      double s = 0.0;
      for (int j = 0; j < K; ++j) s += A(i, j) * w_n[j];
      next[i] = s;
      top = std::max(top, s);
    }
    if (!(top > 0.0) || !std::isfinite(top))
      throw InputError("HMM: the backward pass underflowed at sample " + std::to_string(t) + " of " + Seq(sequence) +
                       "; the model cannot explain it (more states, a larger reg or the ergodic topology may)");
    beta = next / top;
  }
}

// everything one E-step needs, kept across iterations
struct Workspace {
  Eigen::MatrixXd log_b, b, alpha, gamma, w;  // per sample, K contiguous for the recursions (K x N)
  Eigen::MatrixXd alpha_t, gamma_t, w_t;      // the same transposed for the M-step sums    (N x K)
  Eigen::VectorXd c, shift;                   // (N)
  Eigen::VectorXd column;                     // (N)
  Eigen::MatrixXd scratch;                    // (D x N)
  Eigen::MatrixXd centred, weighted;          // (N x D)
};

// forward over every sequence under `hmm`; with `posteriors`, also gamma and w. Returns the total
// log-likelihood
double EStep(const HiddenMarkovModel& hmm, const Stacked& data, Workspace* ws, bool posteriors) {
  const int K = hmm.K();
  const Eigen::Index N = data.X.cols();
  LogEmissions(hmm.states, data.X, &ws->log_b, &ws->column, &ws->scratch);
  ws->shift = ws->log_b.colwise().maxCoeff().transpose();
  ws->b = (ws->log_b.rowwise() - ws->shift.transpose()).array().exp();
  ws->alpha.resize(K, N);
  ws->c.resize(N);
  double loglik = 0.0;
  const int M = static_cast<int>(data.offset.size()) - 1;
  for (int m = 0; m < M; ++m) {
    const int o = data.offset[m];
    const int T = data.offset[m + 1] - o;
    loglik += ScaledForward(hmm.transition, hmm.initial, ws->log_b, o, T, &ws->b, &ws->alpha, &ws->c, &ws->shift, m);
  }
  if (!posteriors) return loglik;
  ws->gamma.resize(K, N);
  ws->w.resize(K, N);
  for (int m = 0; m < M; ++m) {
    const int o = data.offset[m];
    ScaledBackward(hmm.transition, ws->b, ws->alpha, ws->c, o, data.offset[m + 1] - o, &ws->gamma, &ws->w, m);
  }
  return loglik;
}

// re-estimates `hmm` from the posteriors in ws (thesis eqs. 2.17-2.20 summed over sequences).
// Every sum over samples is a dot product of two contiguous columns of the N x . layouts: with
// D and K this small that beats a general matrix product, which would spend its time packing
void MStep(const Stacked& data, Workspace* ws, const HmmOptions& options, HiddenMarkovModel* hmm) {
  const int K = hmm->K();
  const int D = hmm->D();
  const Eigen::Index N = data.X.cols();
  const int M = static_cast<int>(data.offset.size()) - 1;
  ws->gamma_t = ws->gamma.transpose();

  // initial state: gamma of each sequence's first sample, averaged
  Eigen::VectorXd initial = Eigen::VectorXd::Zero(K);
  for (int m = 0; m < M; ++m) initial += ws->gamma.col(data.offset[m]);
  hmm->initial = initial / initial.sum();

  // transitions: sum_t xi_t(i, j) = a_ij sum_t alpha_t(i) w_{t+1}(j); w is 0 at every sequence's
  // first sample, so one sum over all samples adds nothing across sequence boundaries.
  // A zero a_ij stays zero; a state never left keeps its row
  if (N > 1) {
    ws->alpha_t = ws->alpha.transpose();
    ws->w_t = ws->w.transpose();
    for (int i = 0; i < K; ++i) {
      Eigen::RowVectorXd xi(K);
      for (int j = 0; j < K; ++j)
        xi(j) = hmm->transition(i, j) == 0.0 ? 0.0
                                             : hmm->transition(i, j) *
                                                   ws->alpha_t.col(i).head(N - 1).dot(ws->w_t.col(j).tail(N - 1));
      const double row = xi.sum();
      if (row > 0.0 && std::isfinite(row)) hmm->transition.row(i) = xi / row;
    }
  }

  // emissions: gamma-weighted means and centred covariances, + reg
  const Eigen::VectorXd occupancy = ws->gamma.rowwise().sum();
  ws->centred.resize(N, D);
  ws->weighted.resize(N, D);
  for (int k = 0; k < K; ++k) {
    if (!(occupancy(k) > kEmptyState)) continue;
    const auto g = ws->gamma_t.col(k);
    Eigen::VectorXd mu(D);
    for (int d = 0; d < D; ++d) mu(d) = data.Xt.col(d).dot(g) / occupancy(k);
    ws->centred = data.Xt.rowwise() - mu.transpose();
    ws->weighted = ws->centred.array().colwise() * g.array();
    Eigen::MatrixXd S(D, D);
    for (int a = 0; a < D; ++a)
      for (int b = a; b < D; ++b) S(a, b) = S(b, a) = ws->weighted.col(a).dot(ws->centred.col(b)) / occupancy(k);
    S.diagonal().array() += options.reg;
    hmm->states.means.row(k) = mu.transpose();
    hmm->states.covariances[k] = S;
  }
  hmm->states.weights = occupancy / occupancy.sum();
}

}  // namespace

void ValidateHmm(const HiddenMarkovModel& hmm) {
  const int K = hmm.K();
  const int D = hmm.D();
  if (K < 1) throw InputError("HMM: no state");
  if (D < 1) throw InputError("HMM: the states have no dimension");
  if (static_cast<int>(hmm.states.covariances.size()) != K)
    throw InputError("HMM: " + std::to_string(K) + " state means but " +
                     std::to_string(hmm.states.covariances.size()) + " covariances");
  if (hmm.states.weights.size() != 0 && hmm.states.weights.size() != K)
    throw InputError("HMM: " + std::to_string(K) + " states but " + std::to_string(hmm.states.weights.size()) +
                     " state weights");
  if (hmm.transition.rows() != K || hmm.transition.cols() != K)
    throw InputError("HMM: the transition matrix is " + std::to_string(hmm.transition.rows()) + " x " +
                     std::to_string(hmm.transition.cols()) + ", expected " + std::to_string(K) + " x " +
                     std::to_string(K));
  if (hmm.initial.size() != K)
    throw InputError("HMM: the initial distribution has " + std::to_string(hmm.initial.size()) + " entries, expected " +
                     std::to_string(K));
  auto is_distribution = [](const Eigen::VectorXd& p) {
    return p.allFinite() && (p.array() >= 0.0).all() && std::abs(p.sum() - 1.0) < 1e-6;
  };
  for (int i = 0; i < K; ++i)
    if (!is_distribution(hmm.transition.row(i).transpose()))
      throw InputError("HMM: transition row " + std::to_string(i) + " is not a probability distribution");
  if (!is_distribution(hmm.initial)) throw InputError("HMM: the initial distribution does not sum to 1");
  if (!hmm.states.means.allFinite()) throw InputError("HMM: a state mean is NaN or infinite");
  GaussianDensity density;
  for (int k = 0; k < K; ++k) {
    const Eigen::MatrixXd& S = hmm.states.covariances[k];
    if (S.rows() != D || S.cols() != D)
      throw InputError("HMM: the covariance of state " + std::to_string(k) + " is not " + std::to_string(D) + " x " +
                       std::to_string(D));
    if (!S.allFinite() || (S - S.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + S.cwiseAbs().maxCoeff()))
      throw InputError("HMM: the covariance of state " + std::to_string(k) + " is not symmetric");
    if (!density.Set(hmm.states.means.row(k).transpose(), S))
      throw InputError("HMM: the covariance of state " + std::to_string(k) + " is not positive-definite");
  }
}

HiddenMarkovModel InitHmmKBins(const std::vector<Eigen::MatrixXd>& sequences, const HmmOptions& options) {
  const int K = options.states;
  if (K < 1) throw InputError("HMM: the number of states must be at least 1");
  if (sequences.empty()) throw InputError("HMM: no training sequence");
  const int D = static_cast<int>(sequences.front().cols());
  if (D < 1) throw InputError("HMM: the sequences have no channel");
  CheckSequences(sequences, D, K);

  // pool bin k of every sequence: sample t of T falls in bin floor(t K / T)
  Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(D, K);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(K);
  auto bin_of = [K](Eigen::Index t, Eigen::Index T) { return static_cast<int>((t * K) / T); };
  for (const Eigen::MatrixXd& s : sequences)
    for (Eigen::Index t = 0; t < s.rows(); ++t) {
      sums.col(bin_of(t, s.rows())) += s.row(t).transpose();
      counts(bin_of(t, s.rows())) += 1.0;
    }
  HiddenMarkovModel hmm;
  hmm.states.means = (sums.array().rowwise() / counts.transpose().array()).matrix().transpose();
  std::vector<Eigen::MatrixXd> scatter(K, Eigen::MatrixXd::Zero(D, D));
  for (const Eigen::MatrixXd& s : sequences)
    for (Eigen::Index t = 0; t < s.rows(); ++t) {
      const int k = bin_of(t, s.rows());
      const Eigen::VectorXd d = s.row(t).transpose() - hmm.states.means.row(k).transpose();
      scatter[k] += d * d.transpose();
    }
  for (int k = 0; k < K; ++k) {
    scatter[k] /= counts(k);
    scatter[k].diagonal().array() += options.reg;
  }
  hmm.states.covariances = std::move(scatter);
  hmm.states.weights = counts / counts.sum();

  // stay for about the mean bin length, then move on to an allowed state
  double total = 0.0;
  for (const Eigen::MatrixXd& s : sequences) total += static_cast<double>(s.rows());
  const double bin_length = std::max(2.0, total / sequences.size() / K);
  hmm.transition = Eigen::MatrixXd::Zero(K, K);
  for (int i = 0; i < K; ++i) {
    int moves = 0;
    for (int j = 0; j < K; ++j) moves += j != i && Allowed(options, i, j);
    if (moves == 0) {
      hmm.transition(i, i) = 1.0;  // the last left-right state
      continue;
    }
    hmm.transition(i, i) = 1.0 - 1.0 / bin_length;
    for (int j = 0; j < K; ++j)
      if (j != i && Allowed(options, i, j)) hmm.transition(i, j) = 1.0 / bin_length / moves;
  }
  if (options.topology == HmmTopology::kLeftRight) {
    hmm.initial = Eigen::VectorXd::Zero(K);
    hmm.initial(0) = 1.0;
  } else {
    hmm.initial = Eigen::VectorXd::Constant(K, 1.0 / K);
  }
  return hmm;
}

HmmFit BaumWelch(const std::vector<Eigen::MatrixXd>& sequences, HiddenMarkovModel initial, const HmmOptions& options) {
  ValidateHmm(initial);
  CheckSequences(sequences, initial.D(), 1);
  const Stacked data = Stack(sequences);
  const double N = static_cast<double>(data.X.cols());
  Workspace ws;
  HmmFit fit;
  fit.model = std::move(initial);
  double previous = -kInf;
  for (int iteration = 1; iteration <= options.max_iter; ++iteration) {
    const double loglik = EStep(fit.model, data, &ws, true);
    fit.history.push_back(loglik);
    MStep(data, &ws, options, &fit.model);
    fit.iterations = iteration;
    if (options.progress) options.progress(iteration, loglik);
    // scikit-learn's rule: the change of the mean per-sample log-likelihood between E-steps
    if (std::abs(loglik - previous) / N < options.tol) {
      fit.converged = true;
      break;
    }
    previous = loglik;
  }
  fit.loglik = EStep(fit.model, data, &ws, false);
  fit.loglik_mean = fit.loglik / N;
  fit.history.push_back(fit.loglik);
  return fit;
}

HmmFit FitHmm(const std::vector<Eigen::MatrixXd>& sequences, const HmmOptions& options) {
  return BaumWelch(sequences, InitHmmKBins(sequences, options), options);
}

HmmForward ForwardFromLogDensities(const Eigen::MatrixXd& transition, const Eigen::VectorXd& initial,
                                   const Eigen::Ref<const Eigen::MatrixXd>& log_densities) {
  const int K = static_cast<int>(transition.rows());
  HST_ASSERT(transition.cols() == K && initial.size() == K && log_densities.cols() == K &&
             "ForwardFromLogDensities: transition K x K, initial K, log_densities T x K");
  const int T = static_cast<int>(log_densities.rows());
  const Eigen::MatrixXd log_b = log_densities.transpose();
  Eigen::VectorXd shift = log_b.colwise().maxCoeff().transpose();
  Eigen::MatrixXd b = (log_b.rowwise() - shift.transpose()).array().exp();
  Eigen::MatrixXd alpha(K, T);
  Eigen::VectorXd c(T);
  HmmForward out;
  out.loglik = T > 0 ? ScaledForward(transition, initial, log_b, 0, T, &b, &alpha, &c, &shift, 0) : 0.0;
  out.alpha = alpha.transpose();
  out.log_scale = c.array().log() + shift.array();
  return out;
}

HmmForward Forward(const HiddenMarkovModel& hmm, const Eigen::Ref<const Eigen::MatrixXd>& sequence) {
  ValidateHmm(hmm);
  CheckSequences({Eigen::MatrixXd(sequence)}, hmm.D(), 1);
  Eigen::MatrixXd log_b;
  Eigen::VectorXd column;
  Eigen::MatrixXd scratch;
  LogEmissions(hmm.states, sequence.transpose(), &log_b, &column, &scratch);
  return ForwardFromLogDensities(hmm.transition, hmm.initial, log_b.transpose());
}

double LogLikelihood(const HiddenMarkovModel& hmm, const std::vector<Eigen::MatrixXd>& sequences) {
  ValidateHmm(hmm);
  CheckSequences(sequences, hmm.D(), 1);
  const Stacked data = Stack(sequences);
  Workspace ws;
  return EStep(hmm, data, &ws, false);
}

}  // namespace hst::core
