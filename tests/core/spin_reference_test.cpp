#include "core/spin_reference.h"

#include <gtest/gtest.h>

#include "core/quintic_segment.h"

namespace hst::core {
namespace {

TEST(ReferenceProfile, InterpolatesAndDifferentiates) {
  // q_j(t) = (j + 1) t^2 sampled at 10 ms; central differences are exact for quadratics
  const int T = 101;
  Eigen::MatrixXd q(T, 4), f(T, 4);
  for (int k = 0; k < T; ++k) {
    const double t = 0.01 * k;
    for (int j = 0; j < 4; ++j) q(k, j) = (j + 1) * t * t;
    f.row(k).setConstant(t);
  }
  const ReferenceProfile p = MakeReferenceProfile(0.0, 0.01, q, f, SpinTimeline{});
  EXPECT_NEAR(p.end_s(), 1.0, 1e-12);
  const HandReference r = p.At(0.505);
  EXPECT_NEAR(r.q_rad(1), 2 * 0.505 * 0.505, 2 * 0.25e-4 + 1e-12);  // linear-interpolation error
  EXPECT_NEAR(r.qdot_rad_per_s(2), 3 * 2 * 0.505, 1e-9);
  EXPECT_NEAR(r.f_N(0), 0.505, 1e-12);
  // outside the samples: the end poses at rest, without force
  const HandReference before = p.At(-1.0), after = p.At(5.0);
  EXPECT_EQ(before.q_rad, q.row(0).transpose());
  EXPECT_EQ(after.q_rad, q.row(T - 1).transpose());
  EXPECT_TRUE(after.qdot_rad_per_s.isZero());
  EXPECT_TRUE(after.f_N.isZero());
}

TEST(QuinticSegment, MeetsItsSixBoundaryConditions) {
  const QuinticSegment s(1.0, -2.0, 0.5, 3.0, 0.7, -1.0, 0.4);
  EXPECT_NEAR(s.Position(0.0), 1.0, 1e-12);
  EXPECT_NEAR(s.Velocity(0.0), -2.0, 1e-12);
  EXPECT_NEAR(s.Acceleration(0.0), 0.5, 1e-12);
  EXPECT_NEAR(s.Position(0.4), 3.0, 1e-12);
  EXPECT_NEAR(s.Velocity(0.4), 0.7, 1e-10);
  EXPECT_NEAR(s.Acceleration(0.4), -1.0, 1e-9);
  // the derivative is the velocity
  EXPECT_NEAR((s.Position(0.2 + 1e-6) - s.Position(0.2 - 1e-6)) / 2e-6, s.Velocity(0.2), 1e-6);
}

TEST(MinJerk, BlendAndItsIntegral) {
  EXPECT_DOUBLE_EQ(MinJerk(0.0), 0.0);
  EXPECT_DOUBLE_EQ(MinJerk(1.0), 1.0);
  EXPECT_DOUBLE_EQ(MinJerk(0.5), 0.5);
  EXPECT_NEAR(MinJerkRate(0.5), 1.875, 1e-12);  // peak rate of a minimum-jerk move
  EXPECT_NEAR(MinJerkIntegral(1.0), 0.5, 1e-15);
  EXPECT_NEAR((MinJerkIntegral(0.3 + 1e-6) - MinJerkIntegral(0.3 - 1e-6)) / 2e-6, MinJerk(0.3), 1e-8);
}

}  // namespace
}  // namespace hst::core
