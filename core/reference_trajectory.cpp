#include "core/reference_trajectory.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace hst::core {

ReferenceTrajectory ReferenceTrajectory::FromSamples(const Eigen::VectorXd& t_s, const Eigen::MatrixXd& p_m,
                                                     const std::vector<Eigen::Matrix3d>& covariances_m2) {
  const Eigen::Index n = t_s.size();
  if (n < 2) throw InputError("reference trajectory: needs at least 2 samples, got " + std::to_string(n));
  if (p_m.rows() != n || p_m.cols() != 3) {
    throw InputError("reference trajectory: positions must be " + std::to_string(n) + " x 3, got " +
                     std::to_string(p_m.rows()) + " x " + std::to_string(p_m.cols()));
  }
  if (!covariances_m2.empty() && static_cast<Eigen::Index>(covariances_m2.size()) != n) {
    throw InputError("reference trajectory: " + std::to_string(covariances_m2.size()) + " covariances for " +
                     std::to_string(n) + " samples");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(t_s[i]) || !p_m.row(i).allFinite()) {
      throw InputError("reference trajectory: sample " + std::to_string(i + 1) + " is not finite");
    }
    if (i > 0 && !(t_s[i] > t_s[i - 1])) {
      throw InputError("reference trajectory: time does not increase at sample " + std::to_string(i + 1));
    }
  }
  for (std::size_t i = 0; i < covariances_m2.size(); ++i) {
    const Eigen::Matrix3d& c = covariances_m2[i];
    const double size = c.cwiseAbs().maxCoeff();
    if (!c.allFinite() || (c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + size)) {
      throw InputError("reference trajectory: covariance " + std::to_string(i + 1) +
                       " is not a finite symmetric covariance");
    }
    // positive semi-definite up to rounding (a positive diagonal is not enough: guidance's
    // assist-as-needed factorises tube + floor^2 I)
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
    eigen.compute(0.5 * (c + c.transpose()), Eigen::EigenvaluesOnly);
    if (eigen.eigenvalues().minCoeff() < -1e-10 * size) {
      throw InputError("reference trajectory: covariance " + std::to_string(i + 1) +
                       " is not positive semi-definite (smallest eigenvalue " +
                       std::to_string(eigen.eigenvalues().minCoeff()) + ")");
    }
  }

  ReferenceTrajectory r;
  r.t_s_ = t_s;
  r.p_m_ = p_m;
  r.covariances_m2_ = covariances_m2;
  // catmull-rom tangents on non-uniform times; one-sided at the ends
  r.tangents_m_per_s_.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index a = std::max<Eigen::Index>(i - 1, 0);
    const Eigen::Index b = std::min<Eigen::Index>(i + 1, n - 1);
    r.tangents_m_per_s_.row(i) = (p_m.row(b) - p_m.row(a)) / (t_s[b] - t_s[a]);
  }
  return r;
}

ReferencePoint ReferenceTrajectory::At(double t_s) const {
  HST_ASSERT(!empty() && "sampling an empty reference trajectory");
  ReferencePoint out;
  const Eigen::Index n = t_s_.size();
  if (!(t_s > t_s_[0])) {
    out.p_m = p_m_.row(0).transpose();
    if (has_tube()) out.covariance_m2 = covariances_m2_.front();
    return out;
  }
  if (!(t_s < t_s_[n - 1])) {
    out.p_m = p_m_.row(n - 1).transpose();
    if (has_tube()) out.covariance_m2 = covariances_m2_.back();
    return out;
  }
  // the interval [t_i, t_i+1) holding t_s
  const double* begin = t_s_.data();
  const Eigen::Index i = std::upper_bound(begin, begin + n, t_s) - begin - 1;
  const double h = t_s_[i + 1] - t_s_[i];
  const double s = (t_s - t_s_[i]) / h;
  const double s2 = s * s, s3 = s2 * s;
  // cubic hermite basis and its derivative
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  const Eigen::Vector3d p0 = p_m_.row(i).transpose(), p1 = p_m_.row(i + 1).transpose();
  const Eigen::Vector3d m0 = tangents_m_per_s_.row(i).transpose(), m1 = tangents_m_per_s_.row(i + 1).transpose();
  out.p_m = h00 * p0 + h10 * h * m0 + h01 * p1 + h11 * h * m1;
  out.v_m_per_s = (d00 * p0 + d01 * p1) / h + d10 * m0 + d11 * m1;
  if (has_tube()) out.covariance_m2 = (1 - s) * covariances_m2_[i] + s * covariances_m2_[i + 1];
  return out;
}

}  // namespace hst::core
