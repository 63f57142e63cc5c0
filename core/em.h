// Fitting a GaussianMixture (core/gaussian_mixture.h) to data by expectation-maximisation with
// full covariances, and evaluating data under a mixture.
//
// Data is N x D, one point per row (as in scikit-learn). The iteration follows scikit-learn's
// GaussianMixture(covariance_type='full') step for step, so that both agree from the same start:
//   - from the current parameters, the E-step computes log-responsibilities by log-sum-exp and
//     the mean per-point log-likelihood (the "lower bound" scikit-learn tests against tol);
//   - the M-step sets n_k = sum_n r_nk + 10 eps, mu_k = sum_n r_nk x_n / n_k,
//     Sigma_k = sum_n r_nk (x_n - mu_k)(x_n - mu_k)^T / n_k + reg I, w_k = n_k / sum_j n_j;
//   - EM stops after the iteration whose mean log-likelihood differs from the previous one by
//     less than tol, or after max_iter iterations (tol = 0: exactly max_iter).
// Densities go through Cholesky factors (batched triangular solves), never an explicit inverse.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/gaussian_mixture.h"

namespace hst::core {

enum class EmInit {
  kKMeans,    // k-means++ seeding from `seed`, Lloyd iterations, then one-hot responsibilities
  kTimeBins,  // K equal bins of column 0 (the input, e.g. time), then one-hot responsibilities
  kGiven,     // start from `initial` (weights, means, covariances), e.g. another tool's start
  kLabels,    // start from one-hot responsibilities of `initial_labels` (e.g. incremental k-means)
};

// clang-format off
struct EmOptions {
  int components = 1;                // K
  EmInit init = EmInit::kKMeans;
  GaussianMixture initial;           // the start when init == kGiven (K and D must match)
  Eigen::VectorXi initial_labels;    // the start when init == kLabels, values 0..K-1       (N)
  std::uint64_t seed = 0;            // k-means++ seed (kKMeans)
  int kmeans_restarts = 1;           // k-means seedings tried, the lowest inertia is used
  double reg = 1e-6;                 // added to every covariance diagonal at each M-step, >= 0
  double tol = 1e-6;                 // stop when the mean log-likelihood changes by less, >= 0
  int max_iter = 100;                // EM iterations at most, >= 0
};

struct EmResult {
  GaussianMixture model;             // the fitted mixture
  int iterations = 0;                // E+M steps done
  bool converged = false;            // stopped by tol rather than max_iter
  double loglik = 0.0;               // total log-likelihood of the data under `model`
  double loglik_mean = 0.0;          // loglik / N
  std::vector<double> history;       // mean log-likelihood at each iteration's E-step, i.e.
                                     // under the parameters that iteration started from (iterations)
  double seconds = 0.0;              // wall time of the fit, initialisation included
  int reseeds = 0;                   // degenerate components restarted (see FitGaussianMixture)
  std::vector<std::string> warnings; // what was done about degenerate data, for the user
  std::string instruction_set;       // vector instructions the inner loop ran with
};

struct LogLikelihood {
  double total = 0.0;                // sum over points of log p(x_n)
  double mean = 0.0;                 // total / points
  int points = 0;                    // N
};
// clang-format on

// EM from the chosen start. Bad input throws InputError with a message saying what to change:
// non-finite or absurdly large values, K < 1 or more components than points, negative reg or
// tol, a given start of the wrong shape or with weights not summing to 1 or a covariance that
// is not symmetric positive-definite, reg = 0 on data whose covariance is singular (a constant
// channel, duplicated or linearly dependent channels).
// Degenerate data never yields NaN: reg keeps covariances positive-definite; a component whose
// covariance still fails its Cholesky factorisation (reg = 0 and it collapsed onto too few
// points) or turns non-finite is restarted at the worst-explained point with the data's
// covariance (counted in `reseeds`, explained in `warnings`); when that keeps happening the fit
// fails with an InputError suggesting a larger reg or fewer components.
EmResult FitGaussianMixture(const Eigen::Ref<const Eigen::MatrixXd>& data, const EmOptions& options);

// total and mean log-likelihood of data (N x D) under a mixture (the trainee score); `struct`
// because hmm.h's function LogLikelihood() hides the type in a file that includes hmm.h first
struct LogLikelihood EvaluateLogLikelihood(const GaussianMixture& model, const Eigen::Ref<const Eigen::MatrixXd>& data);
// log p(x_n) of each point                                                              (N)
Eigen::VectorXd PointLogLikelihoods(const GaussianMixture& model, const Eigen::Ref<const Eigen::MatrixXd>& data);
// responsibilities p(k | x_n), rows sum to 1                                            (N x K)
Eigen::MatrixXd Responsibilities(const GaussianMixture& model, const Eigen::Ref<const Eigen::MatrixXd>& data);

// throws InputError naming the first problem: shapes (K weights, K x dim means, K dim x dim
// covariances), non-finite numbers, negative weights or a sum off 1 by more than 1e-6,
// covariances not symmetric or not positive-definite
void CheckMixture(const GaussianMixture& model, int dim);

// the mixture one-hot labels (N, values 0..K-1) give, as scikit-learn's initialisation builds it:
// counts, means and covariances (+ reg) of each labelled group; an empty group gets `fallback`'s
// row as its mean, the data's covariance and a negligible weight
GaussianMixture MixtureFromLabels(const Eigen::Ref<const Eigen::MatrixXd>& data, const Eigen::VectorXi& labels,
                                  int components, double reg, const Eigen::MatrixXd& fallback_means);

}  // namespace hst::core
