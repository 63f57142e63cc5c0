// Log-density of one multivariate Gaussian through the Cholesky factor of its covariance.
// Never forms an explicit inverse: log N(x | mu, Sigma) = -(D log 2pi + log|Sigma| + |L^-1 (x-mu)|^2) / 2
// with Sigma = L L^T. Shared by EM, scoring, the HMM emissions and GMR.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace hst::core {

class GaussianDensity {
 public:
  GaussianDensity() = default;

  // factor the covariance; false (and the density unusable) when Sigma is not positive-definite
  bool Set(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance);

  int dim() const { return static_cast<int>(mean_.size()); }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::MatrixXd& cholesky_lower() const { return lower_; }  // L, Sigma = L L^T
  double log_det() const { return log_det_; }                        // log |Sigma|

  // log N(x | mu, Sigma) of one point
  double LogDensity(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  // log densities of many points given as columns of X (D x N) into out (N); no allocation when
  // scratch already has the shape D x N
  void LogDensityColumns(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Ref<Eigen::VectorXd> out,
                         Eigen::MatrixXd* scratch) const;

 private:
  Eigen::VectorXd mean_;
  Eigen::MatrixXd lower_;
  double log_det_ = 0.0;
  double log_norm_ = 0.0;  // -(D log 2pi + log|Sigma|) / 2
};

}  // namespace hst::core
