#include "core/finger_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hst::core {
namespace {

PlanarFinger RightFinger() {
  PlanarFinger f;
  f.base_W_m = Eigen::Vector2d(0.17, -0.08);
  f.l1_m = 0.10;
  f.l2_m = 0.10;
  f.elbow_sign = 1.0;
  return f;
}

TEST(FingerKinematics, ForwardKinematicsIsEquation2_22) {
  const PlanarFinger f = RightFinger();
  const Eigen::Vector2d q(0.3, 0.9);
  const Eigen::Vector2d p = FingertipPosition(f, q);
  EXPECT_NEAR(p.x(), 0.17 + 0.1 * std::cos(0.3) + 0.1 * std::cos(1.2), 1e-15);
  EXPECT_NEAR(p.y(), -0.08 + 0.1 * std::sin(0.3) + 0.1 * std::sin(1.2), 1e-15);
  // straight along +x at q = 0
  EXPECT_NEAR(FingertipPosition(f, Eigen::Vector2d::Zero()).x(), 0.37, 1e-15);
}

TEST(FingerKinematics, JacobianMatchesFiniteDifferences) {
  const PlanarFinger f = RightFinger();
  const Eigen::Vector2d q(1.1, 2.0);
  const Eigen::Matrix2d J = FingerJacobian(f, q);
  const double h = 1e-7;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d dq = Eigen::Vector2d::Zero();
    dq(j) = h;
    const Eigen::Vector2d col = (FingertipPosition(f, q + dq) - FingertipPosition(f, q - dq)) / (2 * h);
    EXPECT_NEAR((J.col(j) - col).norm(), 0.0, 1e-9) << "column " << j;
  }
}

TEST(FingerKinematics, InverseKinematicsRoundTripsOnBothElbowBranches) {
  for (double sign : {1.0, -1.0}) {
    PlanarFinger f = RightFinger();
    f.elbow_sign = sign;
    const Eigen::Vector2d target(0.112, 0.01);
    const auto q = FingerInverseKinematics(f, target);
    ASSERT_TRUE(q.has_value());
    EXPECT_NEAR((FingertipPosition(f, *q) - target).norm(), 0.0, 1e-13);
    EXPECT_GT(sign * (*q)(1), 0.0) << "the elbow branch follows elbow_sign";
  }
}

TEST(FingerKinematics, OutOfReachHasNoSolution) {
  const PlanarFinger f = RightFinger();
  EXPECT_FALSE(FingerInverseKinematics(f, f.base_W_m + Eigen::Vector2d(0.2001, 0.0)).has_value());
  EXPECT_FALSE(FingerInverseKinematics(f, f.base_W_m).has_value());
  // full stretch is still reachable
  EXPECT_TRUE(FingerInverseKinematics(f, f.base_W_m + Eigen::Vector2d(0.0, 0.2)).has_value());
}

TEST(FingerKinematics, JacobianTransposeMapsForceToTorqueByVirtualWork) {
  // tau . dq = F . dp for a small motion (eq. 2.25)
  const PlanarFinger f = RightFinger();
  const Eigen::Vector2d q(0.7, 1.9), F(3.0, -2.0), dq(1e-6, -2e-6);
  const Eigen::Vector2d tau = FingerJacobian(f, q).transpose() * F;
  const Eigen::Vector2d dp = FingertipPosition(f, q + dq) - FingertipPosition(f, q);
  EXPECT_NEAR(tau.dot(dq), F.dot(dp), 1e-11);
}

}  // namespace
}  // namespace hst::core
