// Gaussian mixture regression (GMR): the distribution of some columns of a GaussianMixture (the
// outputs) given the others (the inputs), moment-matched to one Gaussian per query.
//
// For an input x (thesis eqs. 2.5-2.8; Calinon, "Robot Programming by Demonstration", 2009):
//   h_k(x)  = pi_k N(x | mu_k^I, S_k^I) / sum_j pi_j N(x | mu_j^I, S_j^I)     responsibilities
//   m_k(x)  = mu_k^O + A_k (x - mu_k^I),   A_k = S_k^OI (S_k^I)^-1             component means
//   S_k^c   = S_k^O - A_k S_k^IO                                              component covariances
//   mean    = sum_k h_k m_k
//   cov     = sum_k h_k (S_k^c + m_k m_k^T) - mean mean^T                      (law of total covariance)
//          or sum_k h_k^2 S_k^c                                               (within-component only)
//
// Everything that does not depend on x is computed once (GaussianMixtureRegression); a GmrQuery
// owns a copy of it plus its scratch, so one query allocates nothing and fits a 1 kHz loop.
// Responsibilities are computed in the log domain (log-sum-exp): far outside the data the
// component with the largest pi_k N(x | mu_k^I, S_k^I) (the nearest in Mahalanobis distance,
// offset by its log-normaliser) takes weight 1 instead of every weight becoming 0/0, and the
// output follows that component's regression line.
#pragma once

#include "core/gaussian_mixture.h"

#include <Eigen/Core>
#include <vector>

namespace hst::core {

// how the covariance of the moment-matched output Gaussian is formed
enum class GmrCovariance {
  kTotal,            // law of total covariance: spread within and between components (default)
  kWithinComponent,  // sum_k h_k^2 S_k^c, the standard form of Calinon et al. (2007, 2009) and of the
                     // thesis' ref. [22]: the output as a linear combination of independent Gaussians
};

// clang-format off
struct GmrOptions {
  std::vector<int> inputs{0};    // GMM columns given as input; default column 0 (time)           (I)
  std::vector<int> outputs;      // GMM columns predicted; empty = every column that is no input  (O)
  GmrCovariance covariance = GmrCovariance::kTotal;
};

struct GmrResult {
  Eigen::MatrixXd means;                     // conditional means, one row per query            (T x O)
  std::vector<Eigen::MatrixXd> covariances;  // conditional covariances                         (T of O x O)
  Eigen::MatrixXd weights;                   // responsibilities h_k of each query, rows sum to 1 (T x K)
};
// clang-format on

// the query-independent part of GMR, precomputed per component
class GaussianMixtureRegression {
 public:
  // throws InputError when the column split is invalid (out of range, duplicate, overlapping,
  // empty) or a component's input block S_k^I is not positive-definite, or the weights are unusable
  explicit GaussianMixtureRegression(const GaussianMixture& gmm, GmrOptions options = {});

  int K() const { return static_cast<int>(log_prior_.size()); }
  int input_dim() const { return static_cast<int>(options_.inputs.size()); }
  int output_dim() const { return static_cast<int>(options_.outputs.size()); }
  const GmrOptions& options() const { return options_; }  // with outputs filled in

  // one query per row of `inputs` (T x I); throws InputError when the column count is not I
  GmrResult Reproduce(const Eigen::Ref<const Eigen::MatrixXd>& inputs) const;

 private:
  friend class GmrQuery;
  // clang-format off
  GmrOptions options_;
  Eigen::VectorXd log_prior_;      // log pi_k                                              (K)
  Eigen::VectorXd log_norm_in_;    // -(I log 2pi + log|S_k^I|) / 2                         (K)
  Eigen::MatrixXd mean_in_;        // mu_k^I, one column per component                      (I x K)
  Eigen::MatrixXd mean_out_;       // mu_k^O, one column per component                      (O x K)
  Eigen::MatrixXd lower_in_;       // Cholesky factors L_k of S_k^I, side by side           (I x I*K)
  Eigen::RowVectorXd inv_sd_in_;   // 1 / L_k when I = 1 (the common case: time alone)      (K)
  Eigen::MatrixXd regression_;     // A_k = S_k^OI (S_k^I)^-1, side by side                 (O x I*K)
  Eigen::MatrixXd cond_cov_;       // S_k^c = S_k^O - A_k S_k^IO, one flattened per column  (O*O x K)
  // clang-format on
};

// one GMR evaluator with its own storage: construct once (allocates), then query without
// allocating; not thread-safe (give each thread its own)
class GmrQuery {
 public:
  explicit GmrQuery(GaussianMixtureRegression gmr);

  const GaussianMixtureRegression& model() const { return gmr_; }

  // conditional mean (O) and covariance (O x O) at one input (I)
  void Query(const Eigen::Ref<const Eigen::VectorXd>& input, Eigen::Ref<Eigen::VectorXd> mean,
             Eigen::Ref<Eigen::MatrixXd> covariance);
  // conditional mean only (the servo loop's reference), skipping the covariance
  void QueryMean(const Eigen::Ref<const Eigen::VectorXd>& input, Eigen::Ref<Eigen::VectorXd> mean);
  // responsibilities h_k of the last Query/QueryMean                                      (K)
  const Eigen::VectorXd& weights() const { return weights_; }

  // log N(x | mu_k^I, S_k^I) of every component, without the prior (GMRa's emissions)      (K)
  void InputLogDensities(const Eigen::Ref<const Eigen::VectorXd>& input, Eigen::Ref<Eigen::VectorXd> out);
  // the moment-matched output for given component weights h (K, non-negative, sum 1): what
  // Query does after computing its own h; GMRa passes the normalised forward variable
  void QueryWithWeights(const Eigen::Ref<const Eigen::VectorXd>& input,
                        const Eigen::Ref<const Eigen::VectorXd>& h, Eigen::Ref<Eigen::VectorXd> mean,
                        Eigen::Ref<Eigen::MatrixXd> covariance);

 private:
  void Whiten(const Eigen::Ref<const Eigen::VectorXd>& input);  // diff_ and log_density_
  void Responsibilities();                                       // weights_ from log_density_
  // cond_means_ and the weighted mean from diff_ and weights_, then the covariance unless null
  void Combine(Eigen::Ref<Eigen::VectorXd> mean, Eigen::Ref<Eigen::MatrixXd>* covariance);

  // clang-format off
  GaussianMixtureRegression gmr_;
  Eigen::MatrixXd diff_;           // x - mu_k^I per component                              (I x K)
  Eigen::VectorXd whitened_;       // L_k^-1 (x - mu_k^I) of the current component          (I)
  Eigen::VectorXd log_density_;    // log N(x | mu_k^I, S_k^I)                              (K)
  Eigen::VectorXd weights_;        // h_k                                                   (K)
  Eigen::MatrixXd cond_means_;     // m_k(x), one column per component                      (O x K)
  // clang-format on
};

}  // namespace hst::core
