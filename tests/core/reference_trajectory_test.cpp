// ReferenceTrajectory: interpolation through the samples, velocities, ends, bad input.
#include "core/reference_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"

namespace hst::core {
namespace {

TEST(ReferenceTrajectory, PassesThroughEverySample) {
  Eigen::VectorXd t(5);
  t << 0.0, 0.3, 0.5, 1.2, 2.0;
  Eigen::MatrixXd p(5, 3);
  p << 0, 0, 0, 0.01, 0.02, 0.0, 0.02, 0.01, -0.01, 0.0, -0.01, 0.02, 0.01, 0.0, 0.0;
  const ReferenceTrajectory r = ReferenceTrajectory::FromSamples(t, p);
  for (int i = 0; i < 5; ++i) {
    EXPECT_LT((r.At(t[i]).p_m - p.row(i).transpose()).norm(), 1e-15) << i;
  }
  EXPECT_DOUBLE_EQ(r.duration_s(), 2.0);
  EXPECT_FALSE(r.has_tube());
}

TEST(ReferenceTrajectory, StraightLineAtConstantSpeedIsExact) {
  const int n = 40;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, 3.9);
  Eigen::MatrixXd p(n, 3);
  const Eigen::Vector3d v(0.02, -0.01, 0.005);
  for (int i = 0; i < n; ++i) p.row(i) = (t[i] * v).transpose();
  const ReferenceTrajectory r = ReferenceTrajectory::FromSamples(t, p);
  for (double s = 0.05; s < 3.85; s += 0.137) {
    const ReferencePoint q = r.At(s);
    EXPECT_LT((q.p_m - s * v).norm(), 1e-14);
    EXPECT_LT((q.v_m_per_s - v).norm(), 1e-12);
  }
}

TEST(ReferenceTrajectory, VelocityIsTheDerivativeOfPosition) {
  const int n = 12;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, 2.0);
  Eigen::MatrixXd p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) << std::sin(t[i]) * 0.03, std::cos(2 * t[i]) * 0.02, t[i] * t[i] * 0.01;
  const ReferenceTrajectory r = ReferenceTrajectory::FromSamples(t, p);
  const double h = 1e-6;
  for (double s = 0.1; s < 1.9; s += 0.093) {
    const Eigen::Vector3d numeric = (r.At(s + h).p_m - r.At(s - h).p_m) / (2 * h);
    EXPECT_LT((r.At(s).v_m_per_s - numeric).norm(), 1e-6) << s;
  }
  // continuous at a knot
  const double knot = t[5];
  EXPECT_LT((r.At(knot - 1e-9).v_m_per_s - r.At(knot + 1e-9).v_m_per_s).norm(), 1e-6);
}

TEST(ReferenceTrajectory, HoldsTheEndsWithZeroVelocity) {
  Eigen::VectorXd t(2);
  t << 1.0, 2.0;
  Eigen::MatrixXd p(2, 3);
  p << 0, 0, 0, 0.01, 0, 0;
  const ReferenceTrajectory r = ReferenceTrajectory::FromSamples(t, p);
  EXPECT_EQ(r.At(0.0).p_m, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.At(0.0).v_m_per_s, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.At(5.0).p_m, Eigen::Vector3d(0.01, 0, 0));
  EXPECT_EQ(r.At(5.0).v_m_per_s, Eigen::Vector3d::Zero());
}

TEST(ReferenceTrajectory, InterpolatesTheTubeCovariance) {
  Eigen::VectorXd t(2);
  t << 0.0, 1.0;
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(2, 3);
  std::vector<Eigen::Matrix3d> cov = {Eigen::Matrix3d::Identity() * 1e-6, Eigen::Matrix3d::Identity() * 3e-6};
  const ReferenceTrajectory r = ReferenceTrajectory::FromSamples(t, p, cov);
  EXPECT_TRUE(r.has_tube());
  EXPECT_NEAR(r.At(0.5).covariance_m2(1, 1), 2e-6, 1e-18);
}

TEST(ReferenceTrajectory, RejectsBadInputWithAMessage) {
  Eigen::VectorXd t(3);
  t << 0.0, 0.5, 0.5;
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(3, 3);
  EXPECT_THROW(ReferenceTrajectory::FromSamples(t, p), InputError);  // not increasing
  t << 0.0, 0.5, 1.0;
  EXPECT_THROW(ReferenceTrajectory::FromSamples(t, Eigen::MatrixXd::Zero(3, 2)), InputError);
  p(1, 1) = std::numeric_limits<double>::quiet_NaN();
  try {
    ReferenceTrajectory::FromSamples(t, p);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReferenceTrajectory::FromSamples(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Zero(1, 3)), InputError);
}

}  // namespace
}  // namespace hst::core
