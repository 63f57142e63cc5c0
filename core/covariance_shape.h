// The shape of a Gaussian's covariance: principal axes and the k-sigma contour, as plain geometry.
// The plot widget draws 2-D ellipses from these points and the 3-D view builds ellipsoids and the
// GMR uncertainty tube from the axes; neither does any linear algebra of its own.
#pragma once

#include <Eigen/Core>

namespace hst::core {

// clang-format off
template <int D>
struct PrincipalAxes {
  Eigen::Matrix<double, D, D> axes;          // unit eigenvectors as columns, right-handed for D = 3
  Eigen::Matrix<double, D, 1> sigmas;        // standard deviation along each axis, descending (>= 0)
};
// clang-format on

using PrincipalAxes2 = PrincipalAxes<2>;
using PrincipalAxes3 = PrincipalAxes<3>;

// eigen-decomposition of a symmetric covariance; tiny negative eigenvalues from round-off clamp to 0
PrincipalAxes2 Principal2(const Eigen::Matrix2d& covariance);
PrincipalAxes3 Principal3(const Eigen::Matrix3d& covariance);

// the k-sigma contour of a 2-D Gaussian: points mean + k * A * (cos a, sin a) with Sigma = A A^T,
// a = 2 pi i / n, i = 0..n-1 (a closed polygon, last point not repeated)             (2 x n)
Eigen::Matrix2Xd EllipsePoints(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                               double k_sigma, int n);

// the 2 x 2 covariance of the (dims[0], dims[1]) marginal of a D x D covariance
Eigen::Matrix2d Marginal2(const Eigen::MatrixXd& covariance, int dim0, int dim1);

}  // namespace hst::core
