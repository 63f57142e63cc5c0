// Pid: each term against hand-computed values, anti-windup, no derivative kick, presets.
#include "core/pid.h"

#include <gtest/gtest.h>

namespace hst::core {
namespace {

PidGains Gains(double kp, double ki, double kd) {
  PidGains g;
  g.kp_N_per_m = kp;
  g.ki_N_per_m_s = ki;
  g.kd_Ns_per_m = kd;
  g.integral_limit_N = 100.0;
  g.output_limit_N = 100.0;
  return g;
}

TEST(Pid, ProportionalTermPerAxis) {
  Pid pid(Gains(1000.0, 0.0, 0.0));
  const Eigen::Vector3d u = pid.Update(Eigen::Vector3d(0.01, -0.002, 0.0), Eigen::Vector3d::Zero(),
                                       Eigen::Vector3d::Zero(), 0.001);
  EXPECT_NEAR(u.x(), 10.0, 1e-12);
  EXPECT_NEAR(u.y(), -2.0, 1e-12);
  EXPECT_NEAR(u.z(), 0.0, 1e-12);
}

TEST(Pid, IntegralAccumulatesErrorTimesDt) {
  Pid pid(Gains(0.0, 50.0, 0.0));
  Eigen::Vector3d u;
  for (int i = 0; i < 100; ++i) {
    u = pid.Update(Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.001);
  }
  // 50 N/(m s) * 0.01 m * 0.1 s
  EXPECT_NEAR(u.x(), 0.05, 1e-12);
}

TEST(Pid, IntegralIsClampedSoItCannotWindUp) {
  PidGains g = Gains(0.0, 1000.0, 0.0);
  g.integral_limit_N = 0.5;
  Pid pid(g);
  for (int i = 0; i < 10000; ++i) {
    pid.Update(Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.001);
  }
  EXPECT_NEAR(pid.integral_term_N().x(), 0.5, 1e-12);
  // once the error reverses, the output reverses within one step instead of unwinding for ages
  const Eigen::Vector3d u =
      pid.Update(Eigen::Vector3d(-0.05, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.001);
  EXPECT_LT(u.x(), 0.5);
}

TEST(Pid, NoIntegrationWhileTheOutputSaturatesTheSameWay) {
  PidGains g = Gains(1000.0, 100.0, 0.0);
  g.output_limit_N = 4.0;
  Pid pid(g);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d u =
        pid.Update(Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.001);
    EXPECT_LE(u.x(), 4.0);
  }
  EXPECT_EQ(pid.integral_term_N().x(), 0.0);  // 20 N of P alone saturates: the integral stayed put
}

TEST(Pid, DerivativeActsOnTheMeasurementSoASetpointStepDoesNotKick) {
  Pid pid(Gains(0.0, 0.0, 20.0));
  pid.Update(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.001);
  const Eigen::Vector3d u =
      pid.Update(Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.001);
  EXPECT_EQ(u.x(), 0.0);
}

TEST(Pid, DerivativeOfAConstantVelocityConvergesToKdTimesVelocityError) {
  Pid pid(Gains(0.0, 0.0, 10.0));
  Eigen::Vector3d u;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d y(0.1 * i * 0.001, 0, 0);  // moving at 0.1 m/s
    u = pid.Update(y, Eigen::Vector3d(0.1, 0, 0), y, 0.001);
  }
  EXPECT_NEAR(pid.filtered_velocity_m_per_s().x(), 0.1, 1e-9);
  EXPECT_NEAR(u.x(), 0.0, 1e-8);  // reference rate matches the measured rate
}

TEST(Pid, DerivativeFilterAttenuatesQuantisationNoise) {
  PidGains g = Gains(0.0, 0.0, 15.0);
  g.derivative_cutoff_Hz = 40.0;
  Pid pid(g);
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    // one encoder count (64 um) of alternating noise: a raw difference would be 64 mm/s
    const Eigen::Vector3d y((i % 2) * 6.4e-5, 0, 0);
    const Eigen::Vector3d u = pid.Update(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), y, 0.001);
    if (i > 100) worst = std::max(worst, std::abs(u.x()));
  }
  EXPECT_LT(worst, 15.0 * 0.064 * 0.25);  // well under a quarter of the unfiltered kick
}

TEST(Pid, OutputIsClampedPerAxis) {
  PidGains g = Gains(1000.0, 0.0, 0.0);
  g.output_limit_N = 3.0;
  Pid pid(g);
  const Eigen::Vector3d u =
      pid.Update(Eigen::Vector3d(1.0, -1.0, 0.001), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.001);
  EXPECT_EQ(u.x(), 3.0);
  EXPECT_EQ(u.y(), -3.0);
  EXPECT_NEAR(u.z(), 1.0, 1e-12);
}

TEST(Pid, PaperPresetReadInCentimetres) {
  const PidGains paper = PaperPidGains();
  EXPECT_DOUBLE_EQ(paper.kp_N_per_m, 1000.0);
  EXPECT_DOUBLE_EQ(paper.ki_N_per_m_s, 0.1);
  EXPECT_DOUBLE_EQ(paper.kd_Ns_per_m, 25.0);
  EXPECT_FALSE(WithinStabilityLimits(paper, 3000.0, 20.0));  // Kd above CHAI3D's 20 N s/m
  const PidGains clamped = ClampToStabilityLimits(paper, 3000.0, 20.0);
  EXPECT_DOUBLE_EQ(clamped.kp_N_per_m, 1000.0);
  EXPECT_DOUBLE_EQ(clamped.kd_Ns_per_m, 20.0);
  const PidGains literal = PaperPidGainsLiteralSi();
  EXPECT_DOUBLE_EQ(literal.kp_N_per_m, 10.0);
  EXPECT_DOUBLE_EQ(literal.kd_Ns_per_m, 0.25);
}

TEST(Pid, DefaultGainsStayWithinTheFalconStabilityLimits) {
  EXPECT_TRUE(WithinStabilityLimits(DefaultGuidancePidGains(), 3000.0, 20.0));
}

TEST(Pid, ResetForgetsHistory) {
  Pid pid(Gains(0.0, 100.0, 10.0));
  for (int i = 0; i < 10; ++i) {
    pid.Update(Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d(0.001 * i, 0, 0), 0.001);
  }
  pid.Reset();
  EXPECT_EQ(pid.integral_term_N(), Eigen::Vector3d::Zero());
  EXPECT_EQ(pid.filtered_velocity_m_per_s(), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace hst::core
