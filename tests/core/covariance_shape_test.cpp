#include "core/covariance_shape.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>

namespace hst::core {
namespace {

TEST(CovarianceShape, AxesOfADiagonalCovarianceAreSortedMajorFirst) {
  const PrincipalAxes3 p = Principal3(Eigen::Vector3d(1.0, 9.0, 4.0).asDiagonal());
  EXPECT_NEAR(p.sigmas(0), 3.0, 1e-12);
  EXPECT_NEAR(p.sigmas(1), 2.0, 1e-12);
  EXPECT_NEAR(p.sigmas(2), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(p.axes(1, 0)), 1.0, 1e-12);  // major axis along y
  EXPECT_NEAR(std::abs(p.axes(2, 1)), 1.0, 1e-12);
  EXPECT_NEAR(p.axes.determinant(), 1.0, 1e-12);  // a rotation, never a reflection
}

TEST(CovarianceShape, AxesReconstructTheCovariance) {
  Eigen::Matrix3d c;
  c << 4.0, 1.2, -0.5, 1.2, 2.0, 0.3, -0.5, 0.3, 1.0;
  const PrincipalAxes3 p = Principal3(c);
  const Eigen::Matrix3d back = p.axes * p.sigmas.array().square().matrix().asDiagonal() * p.axes.transpose();
  EXPECT_LT((back - c).norm(), 1e-12);
}

TEST(CovarianceShape, RoundOffNegativeEigenvaluesClampToZero) {
  Eigen::Matrix2d c;
  c << 1.0, 1.0, 1.0, 1.0 - 1e-17;
  const PrincipalAxes2 p = Principal2(c);
  EXPECT_GE(p.sigmas(1), 0.0);
  EXPECT_NEAR(p.sigmas(0), std::sqrt(2.0), 1e-9);
}

TEST(CovarianceShape, EllipsePointsLieOnTheKSigmaContour) {
  Eigen::Matrix2d c;
  c << 2.0, 0.6, 0.6, 1.0;
  const Eigen::Vector2d mu(1.0, -2.0);
  const Eigen::Matrix2Xd pts = EllipsePoints(mu, c, 2.0, 32);
  ASSERT_EQ(pts.cols(), 32);
  // Mahalanobis distance of every contour point is k
  for (int i = 0; i < pts.cols(); ++i) {
    const Eigen::Vector2d d = pts.col(i) - mu;
    EXPECT_NEAR(std::sqrt(d.dot(c.inverse() * d)), 2.0, 1e-12);
  }
  // the centroid of a symmetric sampling is the mean
  EXPECT_LT((pts.rowwise().mean() - mu).norm(), 1e-12);
}

TEST(CovarianceShape, MarginalPicksRowsAndColumns) {
  Eigen::Matrix3d c;
  c << 1, 2, 3, 2, 5, 6, 3, 6, 9;
  const Eigen::Matrix2d m = Marginal2(c, 0, 2);
  EXPECT_EQ(m(0, 0), 1);
  EXPECT_EQ(m(0, 1), 3);
  EXPECT_EQ(m(1, 0), 3);
  EXPECT_EQ(m(1, 1), 9);
}

}  // namespace
}  // namespace hst::core
