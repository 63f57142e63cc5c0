// A Gaussian mixture model: K weighted full-covariance Gaussians in D dimensions.
// The plain parameter struct shared by EM (core/em.h), GMR (core/gmr.h), scoring and the model
// file (core/model_io.h).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace hst::core {

// clang-format off
struct GaussianMixture {
  Eigen::VectorXd weights;                   // priors pi_k, non-negative, sum to 1       (K)
  Eigen::MatrixXd means;                     // mu_k, one row per component                (K x D)
  std::vector<Eigen::MatrixXd> covariances;  // Sigma_k, symmetric positive-definite       (K of D x D)

  int K() const { return static_cast<int>(weights.size()); }
  int D() const { return static_cast<int>(means.cols()); }
};
// clang-format on

}  // namespace hst::core
