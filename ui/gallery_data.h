// Canned data for the widget gallery: a figure-eight skill with five demonstrations, a GMM of five
// components, the GMR mean and covariance per step, a trainee attempt, a BIC sweep and a score
// history. Deterministic (closed-form curves, no random numbers), so the gallery is a stable
// golden image.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/gaussian_mixture.h"

namespace hst::ui {

// clang-format off
struct GalleryData {
  std::vector<double> t_s;                   // sample times                             (T)
  std::vector<Eigen::Matrix3Xd> demos_m;     // demonstrations, positions in metres      (M of 3 x T)
  Eigen::Matrix3Xd gmr_mean_m;               // GMR expected position                     (3 x T)
  std::vector<Eigen::Matrix3d> gmr_cov_m2;   // GMR expected covariance                   (T)
  Eigen::Matrix3Xd attempt_m;                // a trainee attempt                          (3 x T)
  core::GaussianMixture gmm;                 // 5 components over (x, y, z)               (K = 5, D = 3)
  std::vector<double> bic_k;                 // K = 1..8
  std::vector<double> bic;                   // BIC of EM fits, one per K
  std::vector<double> bic_incremental;       // BIC along incremental k-means
  std::vector<double> trial;                 // attempt number 1..12
  std::vector<double> trial_loglik;          // mean log-likelihood per attempt
};
// clang-format on

GalleryData MakeGalleryData();

}  // namespace hst::ui
