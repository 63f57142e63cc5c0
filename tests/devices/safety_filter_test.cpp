// SafetyFilter: norm clamp, ramp-in, and zero force on the tick of every fault.
#include "devices/safety_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace hst::dev {
namespace {

DeviceState OkDevice() {
  DeviceState d;
  d.health = DeviceHealth::kOk;
  return d;
}

SafetyInput Input(double t_s, const Eigen::Vector3d& f, const DeviceState& device) {
  SafetyInput in;
  in.t_s = t_s;
  in.f_D_N = f;
  in.device = &device;
  return in;
}

TEST(SafetyFilter, ClampsByNormKeepingDirection) {
  SafetyFilter filter;  // device 8 N, user cap 4 N
  const DeviceState device = OkDevice();
  filter.Arm(0.0);
  const Eigen::Vector3d request(30.0, -40.0, 0.0);  // 50 N
  const Eigen::Vector3d out = filter.Apply(Input(1.0, request, device));
  EXPECT_NEAR(out.norm(), 4.0, 1e-12);
  EXPECT_LE(out.norm(), 4.0);
  EXPECT_NEAR(out.normalized().dot(request.normalized()), 1.0, 1e-12);
  EXPECT_TRUE(filter.status().clamped);
  // a small force passes untouched
  const Eigen::Vector3d small(0.5, 0.2, -0.1);
  EXPECT_EQ(filter.Apply(Input(1.001, small, device)), small);
  EXPECT_FALSE(filter.status().clamped);
}

TEST(SafetyFilter, UserCapNeverExceedsTheDeviceLimit) {
  SafetyLimits limits;
  limits.device_max_force_N = 8.0;
  limits.user_cap_N = 20.0;
  SafetyFilter filter(limits);
  EXPECT_DOUBLE_EQ(filter.force_limit_N(), 8.0);
  filter.SetUserCap(2.5);
  EXPECT_DOUBLE_EQ(filter.force_limit_N(), 2.5);
  filter.SetUserCap(std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(filter.force_limit_N(), 0.0);
}

TEST(SafetyFilter, RampsInLinearlyOverHalfASecondOnEveryArm) {
  SafetyFilter filter;
  const DeviceState device = OkDevice();
  const Eigen::Vector3d request(0.0, 0.0, 10.0);
  filter.Arm(2.0);
  EXPECT_EQ(filter.Apply(Input(2.0, request, device)).norm(), 0.0);
  EXPECT_NEAR(filter.Apply(Input(2.125, request, device)).norm(), 1.0, 1e-12);  // 25 % of 4 N
  EXPECT_NEAR(filter.Apply(Input(2.25, request, device)).norm(), 2.0, 1e-12);
  EXPECT_NEAR(filter.Apply(Input(2.5, request, device)).norm(), 4.0, 1e-12);
  EXPECT_NEAR(filter.Apply(Input(9.0, request, device)).norm(), 4.0, 1e-12);
  // resume after a pause ramps again
  filter.Disarm();
  EXPECT_EQ(filter.Apply(Input(9.1, request, device)).norm(), 0.0);
  filter.Arm(10.0);
  EXPECT_NEAR(filter.Apply(Input(10.05, request, device)).norm(), 0.4, 1e-12);
}

TEST(SafetyFilter, EveryFaultZeroesTheTickThatSeesItAndLatches) {
  struct Case {
    const char* name;
    ServoFault expected;
    void (*inject)(SafetyInput*, DeviceState*);
  };
  const Case cases[] = {
      {"late tick", ServoFault::kMissedDeadline, [](SafetyInput* in, DeviceState*) { in->lateness_s = 0.0051; }},
      {"exception", ServoFault::kEffectException, [](SafetyInput* in, DeviceState*) { in->effect_threw = true; }},
      {"nan force", ServoFault::kNonFiniteForce,
       [](SafetyInput* in, DeviceState*) { in->f_D_N.x() = std::numeric_limits<double>::quiet_NaN(); }},
      {"inf force", ServoFault::kNonFiniteForce,
       [](SafetyInput* in, DeviceState*) { in->f_D_N.z() = -std::numeric_limits<double>::infinity(); }},
      {"nan position", ServoFault::kNonFiniteState,
       [](SafetyInput*, DeviceState* d) { d->p_D_m.y() = std::numeric_limits<double>::quiet_NaN(); }},
      {"unplug", ServoFault::kDeviceFault,
       [](SafetyInput*, DeviceState* d) {
         d->health = DeviceHealth::kFault;
         d->fault_reason = "unplugged";
       }},
      {"stale set-point", ServoFault::kStaleSetpoint, [](SafetyInput* in, DeviceState*) { in->setpoint_age_s = 0.2; }},
      {"too fast", ServoFault::kVelocityLimit,
       [](SafetyInput*, DeviceState* d) { d->v_D_m_per_s = Eigen::Vector3d(2.5, 0, 0); }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    SafetyFilter filter;
    DeviceState device = OkDevice();
    filter.Arm(0.0);
    EXPECT_GT(filter.Apply(Input(1.0, Eigen::Vector3d(1, 1, 1), device)).norm(), 0.0);
    SafetyInput in = Input(1.001, Eigen::Vector3d(1, 1, 1), device);
    c.inject(&in, &device);
    EXPECT_EQ(filter.Apply(in), Eigen::Vector3d::Zero());
    EXPECT_EQ(filter.status().fault, c.expected);
    EXPECT_STRNE(filter.status().reason, "");
    // latched: zero even when the next tick is clean, until cleared and re-armed (with a ramp)
    const DeviceState clean = OkDevice();
    EXPECT_EQ(filter.Apply(Input(1.002, Eigen::Vector3d(1, 1, 1), clean)), Eigen::Vector3d::Zero());
    filter.ClearFault();
    EXPECT_EQ(filter.Apply(Input(1.003, Eigen::Vector3d(1, 1, 1), clean)), Eigen::Vector3d::Zero());
    filter.Arm(1.004);
    EXPECT_EQ(filter.Apply(Input(1.004, Eigen::Vector3d(1, 1, 1), clean)), Eigen::Vector3d::Zero());
    EXPECT_GT(filter.Apply(Input(1.1, Eigen::Vector3d(1, 1, 1), clean)).norm(), 0.0);
  }
}

TEST(SafetyFilter, DeviceThatStopsAnsweringFaultsAfterTheAllowedMisses) {
  SafetyLimits limits;
  limits.max_missed_reads = 3;
  SafetyFilter filter(limits);
  const DeviceState device = OkDevice();
  filter.Arm(0.0);
  SafetyInput in = Input(1.0, Eigen::Vector3d(0, 0, 1), device);
  in.sample_fresh = false;
  for (int i = 0; i < 3; ++i) {
    in.t_s += 0.001;
    EXPECT_GT(filter.Apply(in).norm(), 0.0);
  }
  in.t_s += 0.001;
  EXPECT_EQ(filter.Apply(in), Eigen::Vector3d::Zero());
  EXPECT_EQ(filter.status().fault, ServoFault::kDeviceNotResponding);
}

TEST(SafetyFilter, NoForceWhileHomingAndARampAfterwards) {
  SafetyFilter filter;
  DeviceState device = OkDevice();
  device.health = DeviceHealth::kHoming;
  filter.Arm(0.0);
  EXPECT_EQ(filter.Apply(Input(1.0, Eigen::Vector3d(0, 0, 3), device)), Eigen::Vector3d::Zero());
  EXPECT_FALSE(filter.faulted());
  device.health = DeviceHealth::kOk;
  EXPECT_EQ(filter.Apply(Input(2.0, Eigen::Vector3d(0, 0, 3), device)), Eigen::Vector3d::Zero());
  EXPECT_NEAR(filter.Apply(Input(2.25, Eigen::Vector3d(0, 0, 3), device)).norm(), 2.0, 1e-12);
}

TEST(SafetyFilter, FirstFaultIsTheOneReported) {
  SafetyFilter filter;
  filter.Arm(0.0);
  filter.Trip(ServoFault::kEmergencyStop, "emergency force-off");
  filter.Trip(ServoFault::kVelocityLimit, "later");
  EXPECT_EQ(filter.status().fault, ServoFault::kEmergencyStop);
  EXPECT_STREQ(filter.status().reason, "emergency force-off");
  EXPECT_STREQ(ServoFaultName(ServoFault::kStaleSetpoint), "stale-setpoint");
}

// property: whatever is requested (huge, tiny, non-finite) and whatever happens, the output norm
// never exceeds ramp x min(device limit, user cap)
TEST(SafetyFilter, OutputNeverExceedsTheLimitOverRandomInputs) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> scale(-3.0, 4.0);
  for (int trial = 0; trial < 200; ++trial) {
    SafetyLimits limits;
    limits.device_max_force_N = 1.0 + 9.0 * std::abs(unit(rng));
    limits.user_cap_N = 12.0 * std::abs(unit(rng));
    SafetyFilter filter(limits);
    DeviceState device = OkDevice();
    double t = 0.0;
    filter.Arm(t);
    for (int k = 0; k < 500; ++k) {
      t += 0.001;
      Eigen::Vector3d f(unit(rng), unit(rng), unit(rng));
      f *= std::pow(10.0, scale(rng));
      SafetyInput in = Input(t, f, device);
      const double event = std::abs(unit(rng));
      if (event > 0.995) in.f_D_N[k % 3] = std::numeric_limits<double>::quiet_NaN();
      if (event > 0.990 && event <= 0.995) in.lateness_s = 0.01;
      if (event > 0.985 && event <= 0.990) filter.ClearFault();
      if (event > 0.980 && event <= 0.985) filter.Arm(t);
      const Eigen::Vector3d out = filter.Apply(in);
      ASSERT_TRUE(out.allFinite());
      const double allowed = filter.status().ramp_gain * filter.force_limit_N();
      ASSERT_LE(out.norm(), allowed) << "trial " << trial << " tick " << k;
      ASSERT_LE(out.norm(), limits.device_max_force_N);
    }
  }
}

}  // namespace
}  // namespace hst::dev
