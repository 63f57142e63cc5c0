#include "core/gaussian.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <numbers>

namespace hst::core {
namespace {

TEST(GaussianDensity, MatchesTheClosedFormIn2D) {
  Eigen::Vector2d mu(1.0, -2.0);
  Eigen::Matrix2d sigma;
  sigma << 2.0, 0.6, 0.6, 1.0;
  GaussianDensity g;
  ASSERT_TRUE(g.Set(mu, sigma));

  const Eigen::Vector2d x(0.3, -1.1);
  const Eigen::Vector2d d = x - mu;
  const double expected = -std::log(2.0 * std::numbers::pi) - 0.5 * std::log(sigma.determinant()) -
                          0.5 * d.dot(sigma.inverse() * d);
  EXPECT_NEAR(g.LogDensity(x), expected, 1e-12);
  EXPECT_NEAR(g.log_det(), std::log(sigma.determinant()), 1e-12);

  // the batched form gives the same numbers
  Eigen::MatrixXd X(2, 3);
  X << 0.3, 1.0, 5.0, -1.1, -2.0, 3.0;
  Eigen::VectorXd out(3);
  Eigen::MatrixXd scratch;
  g.LogDensityColumns(X, out, &scratch);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out(i), g.LogDensity(X.col(i)), 1e-12);
}

TEST(GaussianDensity, RejectsCovariancesThatAreNotPositiveDefinite) {
  GaussianDensity g;
  Eigen::Matrix2d singular;
  singular << 1.0, 1.0, 1.0, 1.0;
  EXPECT_FALSE(g.Set(Eigen::Vector2d::Zero(), singular));
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;
  EXPECT_FALSE(g.Set(Eigen::Vector2d::Zero(), indefinite));
  Eigen::Matrix2d nan = Eigen::Matrix2d::Identity();
  nan(0, 0) = std::nan("");
  EXPECT_FALSE(g.Set(Eigen::Vector2d::Zero(), nan));
}

}  // namespace
}  // namespace hst::core
