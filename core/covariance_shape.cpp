#include "core/covariance_shape.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>

#include "core/error.h"

namespace hst::core {

namespace {

template <int D>
PrincipalAxes<D> Principal(const Eigen::Matrix<double, D, D>& covariance) {
  // symmetrise first: covariances from EM are symmetric only up to round-off
  const Eigen::Matrix<double, D, D> sym = 0.5 * (covariance + covariance.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> solver(sym);
  HST_ASSERT(solver.info() == Eigen::Success && "covariance must be finite");
  PrincipalAxes<D> out;
  // Eigen sorts ascending; we want the major axis first
  for (int i = 0; i < D; ++i) {
    out.sigmas(i) = std::sqrt(std::max(0.0, solver.eigenvalues()(D - 1 - i)));
    out.axes.col(i) = solver.eigenvectors().col(D - 1 - i);
  }
  if constexpr (D == 3) {
    // a reflection would turn meshes inside out
    if (out.axes.determinant() < 0) out.axes.col(2) = -out.axes.col(2);
  }
  return out;
}

}  // namespace

PrincipalAxes2 Principal2(const Eigen::Matrix2d& covariance) { return Principal<2>(covariance); }
PrincipalAxes3 Principal3(const Eigen::Matrix3d& covariance) { return Principal<3>(covariance); }

Eigen::Matrix2Xd EllipsePoints(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                               double k_sigma, int n) {
  HST_ASSERT(n >= 3 && "an ellipse needs at least 3 points");
  const PrincipalAxes2 p = Principal2(covariance);
  // A = V diag(sigma): maps the unit circle onto the 1-sigma contour
  const Eigen::Matrix2d A = p.axes * p.sigmas.asDiagonal();
  Eigen::Matrix2Xd points(2, n);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    points.col(i) = mean + k_sigma * A * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  return points;
}

Eigen::Matrix2d Marginal2(const Eigen::MatrixXd& covariance, int dim0, int dim1) {
  HST_ASSERT(dim0 >= 0 && dim1 >= 0 && dim0 < covariance.rows() && dim1 < covariance.rows() &&
             "marginal dimensions must index the covariance");
  Eigen::Matrix2d m;
  m << covariance(dim0, dim0), covariance(dim0, dim1), covariance(dim1, dim0), covariance(dim1, dim1);
  return m;
}

}  // namespace hst::core
