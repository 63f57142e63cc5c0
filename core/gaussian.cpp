#include "core/gaussian.h"

#include <cmath>
#include <numbers>

namespace hst::core {

bool GaussianDensity::Set(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance) {
  mean_ = mean;
  Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  if (llt.info() != Eigen::Success) return false;
  lower_ = llt.matrixL();
  // a factor with a non-positive or non-finite pivot is not a usable density
  const Eigen::VectorXd diag = lower_.diagonal();
  if (!((diag.array() > 0.0).all() && diag.allFinite())) return false;
  log_det_ = 2.0 * diag.array().log().sum();
  log_norm_ = -0.5 * (static_cast<double>(mean.size()) * std::log(2.0 * std::numbers::pi) + log_det_);
  return std::isfinite(log_norm_);
}

double GaussianDensity::LogDensity(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const Eigen::VectorXd z = lower_.triangularView<Eigen::Lower>().solve(x - mean_);
  return log_norm_ - 0.5 * z.squaredNorm();
}

void GaussianDensity::LogDensityColumns(const Eigen::Ref<const Eigen::MatrixXd>& X,
                                        Eigen::Ref<Eigen::VectorXd> out, Eigen::MatrixXd* scratch) const {
  // whiten all points with one triangular solve: Z = L^-1 (X - mu)
  scratch->resize(X.rows(), X.cols());
  scratch->noalias() = X.colwise() - mean_;
  lower_.triangularView<Eigen::Lower>().solveInPlace(*scratch);
  out = (log_norm_ - 0.5 * scratch->colwise().squaredNorm().array()).matrix().transpose();
}

}  // namespace hst::core
