// Hidden Markov model with full-covariance Gaussian emissions (thesis Sec. 2.3; Rabiner, "A
// tutorial on hidden Markov models", 1989; Calinon, "Robot Programming by Demonstration", 2009).
//
// Left-right (the thesis' choice: a state moves on to later states only) or ergodic topology,
// k-bins initialisation, Baum-Welch over several sequences with Rabiner's scaling. The emission
// densities are evaluated in the log domain and shifted per time step before exponentiation, so
// sequences of thousands of samples neither underflow nor lose the far states; a step whose
// reachable states all have negligible density is rescaled in the log domain.
//
// The thesis' eq. 2.10 prints the forward induction with a_ij; the standard form used here is
// alpha_t(j) = (sum_i alpha_{t-1}(i) a_ij) N(x_t | mu_j, Sigma_j), a_ij = p(s_{t+1} = j | s_t = i).
#pragma once

#include "core/gaussian_mixture.h"

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace hst::core {

enum class HmmTopology {
  kLeftRight,  // a_ij = 0 unless i <= j <= i + max_jump; starts in state 0
  kErgodic,    // every transition allowed
};

// clang-format off
struct HiddenMarkovModel {
  GaussianMixture states;      // emissions: means mu_i (K x D), covariances Sigma_i (K of D x D);
                               // weights = each state's share of the training samples (sum 1), kept
                               // for display and GMR, unused by the HMM recursions (may be empty)
  Eigen::MatrixXd transition;  // a_ij = p(s_{t+1} = j | s_t = i), rows sum to 1              (K x K)
  Eigen::VectorXd initial;     // Pi_i = p(s_1 = i), sums to 1                                (K)

  int K() const { return static_cast<int>(states.means.rows()); }
  int D() const { return states.D(); }
};

struct HmmOptions {
  int states = 5;              // K
  HmmTopology topology = HmmTopology::kLeftRight;
  int max_jump = 1;            // left-right: how many states ahead a step may go (1 = next only, 2 = may skip one)
  double reg = 1e-6;           // added to every covariance diagonal at initialisation and each M-step
  double tol = 1e-6;           // stop when the mean per-sample log-likelihood changes by less; 0 = run max_iter
  int max_iter = 100;          // Baum-Welch iterations at most
  std::function<void(int iteration, double loglik)> progress;  // after each iteration, when set
};

struct HmmFit {
  HiddenMarkovModel model;
  double loglik = 0.0;         // log-likelihood of the training sequences under `model`
  double loglik_mean = 0.0;    // the same per sample
  int iterations = 0;          // Baum-Welch iterations run (E-step + M-step each)
  bool converged = false;      // stopped by tol rather than max_iter
  std::vector<double> history; // log-likelihood before each M-step, then under the returned model (iterations + 1)
};

struct HmmForward {
  Eigen::MatrixXd alpha;       // normalised forward variable alpha_t(i) / sum_j alpha_t(j), rows sum to 1 (T x K)
  Eigen::VectorXd log_scale;   // log p(x_t | x_1..x_{t-1}) (log p(x_1) first)                 (T)
  double loglik = 0.0;         // log p(x_1..x_T) = sum of log_scale
};
// clang-format on

// sequences: one matrix per demonstration, one sample per row (T_m x D), as Demonstration::values

// throws InputError naming what is wrong: shapes, a transition row or the initial vector that is
// not a distribution, a covariance that is not symmetric positive-definite, non-finite numbers
void ValidateHmm(const HiddenMarkovModel& hmm);

// the k-bins start: each sequence cut into K equal time bins, bin k of every sequence pooled into
// state k (mean, covariance + reg); transitions from the mean bin length L (a_ii = 1 - 1/max(L, 2),
// the rest spread evenly over the allowed moves); left-right starts in state 0, ergodic anywhere.
// Throws InputError for no sequence, a sequence shorter than K, mismatched widths or NaN/inf.
HiddenMarkovModel InitHmmKBins(const std::vector<Eigen::MatrixXd>& sequences, const HmmOptions& options);

// Baum-Welch from `initial` (zeros of its transition matrix and initial vector stay zero).
// A state that no sample visits keeps its previous emission. Throws InputError for bad sequences
// or a covariance that stops being positive-definite (raise reg).
HmmFit BaumWelch(const std::vector<Eigen::MatrixXd>& sequences, HiddenMarkovModel initial, const HmmOptions& options);

// InitHmmKBins, then BaumWelch
HmmFit FitHmm(const std::vector<Eigen::MatrixXd>& sequences, const HmmOptions& options);

// the scaled forward pass of one sequence (T x D)
HmmForward Forward(const HiddenMarkovModel& hmm, const Eigen::Ref<const Eigen::MatrixXd>& sequence);

// the same recursion on given emission log-densities log N_i(x_t) (T x K), e.g. of the input
// marginals only (GMRa)
HmmForward ForwardFromLogDensities(const Eigen::MatrixXd& transition, const Eigen::VectorXd& initial,
                                   const Eigen::Ref<const Eigen::MatrixXd>& log_densities);

// total log-likelihood of several sequences
double LogLikelihood(const HiddenMarkovModel& hmm, const std::vector<Eigen::MatrixXd>& sequences);

}  // namespace hst::core
