// SimulatedFalcon: physics against analytic answers, end stops, what the driver reports, faults.
#include "devices/simulated_falcon.h"

#include <gtest/gtest.h>

#include <cmath>

#include "devices/mouse_hand.h"

namespace hst::dev {
namespace {

SimulatedFalconOptions Frictionless() {
  SimulatedFalconOptions o;
  o.friction_Ns_per_m = 0.0;
  o.encoder_resolution_m = 0.0;
  return o;
}

TEST(SimulatedFalcon, ConstantForceGivesUniformAcceleration) {
  SimulatedFalcon falcon(Frictionless());
  ASSERT_TRUE(falcon.Open(nullptr));
  const Eigen::Vector3d f(0.3, 0.0, -0.15);
  double t = 0.0;
  for (int k = 0; k < 200; ++k) {
    falcon.BeginTick(t += 0.001);
    DeviceState s;
    ASSERT_TRUE(falcon.Read(&s));
    falcon.WriteForce(f);
  }
  // the force acts from the first write (t = 1 ms) for 199 ms: x = F t^2 / (2 m)
  const double tau = 0.199;
  const Eigen::Vector3d expected = f * tau * tau / (2 * 0.15);
  // semi-implicit Euler at 0.1 ms sub-steps: O(a t h) error
  EXPECT_LT((falcon.true_position_D_m() - expected).norm(), 3e-5);
  EXPECT_LT((falcon.true_velocity_D_m_per_s() - f * tau / 0.15).norm(), 1e-9);
}

TEST(SimulatedFalcon, ViscousFrictionDecaysVelocityExponentially) {
  SimulatedFalconOptions o = Frictionless();
  o.friction_Ns_per_m = 1.5;
  SimulatedFalcon falcon(o);
  ASSERT_TRUE(falcon.Open(nullptr));
  double t = 0.0;
  for (int k = 0; k < 50; ++k) {  // push to some speed
    falcon.BeginTick(t += 0.001);
    falcon.WriteForce(Eigen::Vector3d(1.0, 0, 0));
  }
  falcon.BeginTick(t += 0.001);
  const double v0 = falcon.true_velocity_D_m_per_s().x();
  for (int k = 0; k < 100; ++k) {
    falcon.WriteForce(Eigen::Vector3d::Zero());
    falcon.BeginTick(t += 0.001);
  }
  EXPECT_NEAR(falcon.true_velocity_D_m_per_s().x(), v0 * std::exp(-1.5 / 0.15 * 0.1), 1e-3 * v0);
}

TEST(SimulatedFalcon, EndStopsHoldTheGripInsideTheWorkspace) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  double t = 0.0;
  for (int k = 0; k < 2000; ++k) {
    falcon.BeginTick(t += 0.001);
    falcon.WriteForce(Eigen::Vector3d(8.0, 0, 0));
  }
  // 8 N against 20000 N/m: 0.4 mm past the 50.8 mm end stop
  EXPECT_NEAR(falcon.true_position_D_m().x(), 0.0508 + 8.0 / 20000.0, 2e-5);
  EXPECT_EQ(falcon.Spec().workspace_max_D_m.x(), 0.0508);
}

TEST(SimulatedFalcon, MotorsSaturateByNorm) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  falcon.BeginTick(0.001);
  falcon.WriteForce(Eigen::Vector3d(30.0, 40.0, 0.0));
  EXPECT_NEAR(falcon.motor_force_D_N().norm(), 8.9, 1e-12);
  EXPECT_NEAR(falcon.motor_force_D_N().x() / falcon.motor_force_D_N().y(), 0.75, 1e-12);
  EXPECT_DOUBLE_EQ(falcon.Spec().max_force_N, 8.0);
}

TEST(SimulatedFalcon, ReportsQuantisedPositionAndAFilteredVelocity) {
  SimulatedFalconOptions o;
  o.start_D_m = Eigen::Vector3d(0.01234567, -0.00100001, 0.0);
  SimulatedFalcon falcon(o);
  ASSERT_TRUE(falcon.Open(nullptr));
  falcon.BeginTick(0.001);
  DeviceState s;
  ASSERT_TRUE(falcon.Read(&s));
  const double res = o.encoder_resolution_m;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::remainder(s.p_D_m[i], res), 0.0, 1e-12);
    EXPECT_LE(std::abs(s.p_D_m[i] - o.start_D_m[i]), res / 2 + 1e-12);
  }
  EXPECT_EQ(s.health, DeviceHealth::kOk);
  // moving at constant speed, the estimate converges to the speed
  SimulatedFalconOptions m = Frictionless();
  SimulatedFalcon moving(m, std::make_unique<MouseHand>());
  ASSERT_TRUE(moving.Open(nullptr));
  double t = 0.0;
  OperatorCommand target;
  target.p_D_m = Eigen::Vector3d(0.04, 0, 0);
  moving.ApplyOperatorCommand(target);
  for (int k = 0; k < 60; ++k) {
    moving.BeginTick(t += 0.001);
    moving.Read(&s);
  }
  EXPECT_NEAR(s.v_D_m_per_s.x(), moving.true_velocity_D_m_per_s().x(), 0.1 * moving.true_velocity_D_m_per_s().x());
}

TEST(SimulatedFalcon, LatencyDelaysTheReportedSample) {
  SimulatedFalconOptions o = Frictionless();
  o.faults.latency_s = 0.020;
  SimulatedFalcon falcon(o);
  ASSERT_TRUE(falcon.Open(nullptr));
  double t = 0.0;
  DeviceState s;
  for (int k = 0; k < 100; ++k) {
    falcon.BeginTick(t += 0.001);
    falcon.Read(&s);
    falcon.WriteForce(Eigen::Vector3d(0.15, 0, 0));  // 1 m/s^2
  }
  EXPECT_NEAR(s.t_s, t - 0.020, 1e-12);
  // position 20 ms ago: a (t - 20 ms - 1 ms)^2 / 2
  EXPECT_NEAR(s.p_D_m.x(), 0.5 * std::pow(t - 0.021, 2), 1e-5);  // sub-step Euler error ~4 um
}

TEST(SimulatedFalcon, DropsSamplesAtTheInjectedRate) {
  SimulatedFalconOptions o;
  o.faults.drop_probability = 0.2;
  SimulatedFalcon falcon(o);
  ASSERT_TRUE(falcon.Open(nullptr));
  int dropped = 0;
  DeviceState s;
  for (int k = 0; k < 5000; ++k) {
    falcon.BeginTick(0.001 * (k + 1));
    if (!falcon.Read(&s)) ++dropped;
  }
  EXPECT_NEAR(dropped / 5000.0, 0.2, 0.03);
  EXPECT_EQ(s.health, DeviceHealth::kOk);
}

TEST(SimulatedFalcon, UnplugIsAFaultWithAReasonAndNoForce) {
  SimulatedFalconOptions o;
  o.faults.unplug_at_s = 0.010;
  SimulatedFalcon falcon(o);
  ASSERT_TRUE(falcon.Open(nullptr));
  DeviceState s;
  double t = 0.0;
  for (int k = 0; k < 9; ++k) {
    falcon.BeginTick(t += 0.001);
    ASSERT_TRUE(falcon.Read(&s));
    falcon.WriteForce(Eigen::Vector3d(1, 0, 0));
  }
  falcon.BeginTick(t += 0.001);
  EXPECT_FALSE(falcon.Read(&s));
  EXPECT_EQ(s.health, DeviceHealth::kFault);
  EXPECT_NE(std::string(s.fault_reason).find("unplugged"), std::string::npos);
  EXPECT_EQ(falcon.motor_force_D_N(), Eigen::Vector3d::Zero());
}

TEST(SimulatedFalcon, DeviceWatchdogDropsTheForceWhenTheHostStopsWriting) {
  SimulatedFalconOptions o = Frictionless();
  o.watchdog_s = 0.02;
  SimulatedFalcon falcon(o);
  ASSERT_TRUE(falcon.Open(nullptr));
  falcon.BeginTick(0.001);
  falcon.WriteForce(Eigen::Vector3d(1.0, 0, 0));
  falcon.BeginTick(0.010);
  const double v_after_9ms = falcon.true_velocity_D_m_per_s().x();
  falcon.BeginTick(0.030);  // 9 ms since the write when this interval began: force still on
  EXPECT_NEAR(falcon.true_velocity_D_m_per_s().x(), v_after_9ms + 1.0 / 0.15 * 0.020, 1e-9);
  falcon.BeginTick(0.060);  // 29 ms since the write: the watchdog cut the force
  EXPECT_NEAR(falcon.true_velocity_D_m_per_s().x(), v_after_9ms + 1.0 / 0.15 * 0.020, 1e-9);
}

TEST(SimulatedFalcon, HomingReportsNoTrustworthyPositionAtFirst) {
  SimulatedFalconOptions o;
  o.homing_s = 0.05;
  SimulatedFalcon falcon(o);
  ASSERT_TRUE(falcon.Open(nullptr));
  DeviceState s;
  falcon.BeginTick(0.01);
  falcon.Read(&s);
  EXPECT_EQ(s.health, DeviceHealth::kHoming);
  falcon.BeginTick(0.06);
  falcon.Read(&s);
  EXPECT_EQ(s.health, DeviceHealth::kOk);
}

TEST(SimulatedFalcon, MouseHandDragsTheGripToTheTarget) {
  SimulatedFalcon falcon(SimulatedFalconOptions{}, std::make_unique<MouseHand>());
  ASSERT_TRUE(falcon.Open(nullptr));
  OperatorCommand target;
  target.type = OperatorCommandType::kSetTarget;
  target.p_D_m = Eigen::Vector3d(0.02, -0.01, 0.03);
  falcon.ApplyOperatorCommand(target);
  double t = 0.0;
  for (int k = 0; k < 1500; ++k) {
    falcon.BeginTick(t += 0.001);
    falcon.WriteForce(Eigen::Vector3d::Zero());
  }
  EXPECT_LT((falcon.true_position_D_m() - target.p_D_m).norm(), 1e-4);
  EXPECT_STREQ(falcon.hand()->kind(), "mouse");
}

TEST(SimulatedFalcon, SameSeedSameRun) {
  auto run = [](std::uint64_t seed) {
    SimulatedFalconOptions o;
    o.seed = seed;
    o.faults.jitter_s = 0.002;
    o.faults.drop_probability = 0.05;
    SimulatedFalcon falcon(o);
    falcon.Open(nullptr);
    DeviceState s;
    double sum = 0;
    for (int k = 0; k < 500; ++k) {
      falcon.BeginTick(0.001 * (k + 1));
      if (falcon.Read(&s)) sum += s.t_s;
      falcon.WriteForce(Eigen::Vector3d(0.1 * std::sin(k * 0.01), 0, 0));
    }
    return sum;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

// a trainee session hands the app's device to the session's own loop, whose clock starts again
// from zero: the simulation carries on instead of freezing until the new clock catches up
TEST(SimulatedFalcon, ASecondLoopsClockStartingFromZeroContinuesTheSimulation) {
  const Eigen::Vector3d f(0.2, -0.1, 0.05);
  const auto run = [&](SimulatedFalcon& falcon, double t0, int ticks) {
    for (int k = 1; k <= ticks; ++k) {
      falcon.BeginTick(t0 + k * 0.001);
      DeviceState s;
      ASSERT_TRUE(falcon.Read(&s));
      falcon.WriteForce(f);
    }
  };
  SimulatedFalcon handed(Frictionless()), continuous(Frictionless());
  ASSERT_TRUE(handed.Open(nullptr));
  ASSERT_TRUE(continuous.Open(nullptr));
  run(handed, 0.0, 100);
  run(handed, 0.0, 100);  // the new loop: 1 ms, 2 ms, ... again (its first tick only re-bases)
  run(continuous, 0.0, 199);
  EXPECT_GT(handed.true_velocity_D_m_per_s().norm(), 0.1) << "still moving under the force";
  EXPECT_LT((handed.true_position_D_m() - continuous.true_position_D_m()).norm(), 1e-12);
  EXPECT_LT((handed.true_velocity_D_m_per_s() - continuous.true_velocity_D_m_per_s()).norm(), 1e-12);
}

}  // namespace
}  // namespace hst::dev
