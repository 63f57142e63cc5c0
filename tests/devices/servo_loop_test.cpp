// ServoLoop in virtual time: ramp-in, zero force on the tick of every fault, commands, guidance,
// determinism, and the force limit over randomised runs.
#include "devices/servo_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/gmr_reference.h"
#include "devices/simulated_falcon.h"

namespace hst::dev {
namespace {

// a force effect that pushes with a constant force, and can throw or go NaN at a given time
class TestEffect : public ForceEffect {
 public:
  explicit TestEffect(const Eigen::Vector3d& f) : f_(f) {}
  double throw_at_s = -1.0;
  double nan_at_s = -1.0;
  Eigen::Vector3d Force(double t_s, const DeviceState&) override {
    if (throw_at_s >= 0 && t_s >= throw_at_s) throw std::runtime_error("effect failed");
    if (nan_at_s >= 0 && t_s >= nan_at_s) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    return f_;
  }

 private:
  Eigen::Vector3d f_;
};

ServoConfig Config() {
  ServoConfig c;
  c.walls = false;  // the tests control every force themselves
  return c;
}

ServoSnapshot Last(ServoLoop& loop) {
  ServoSnapshot s;
  loop.Latest(&s);
  return s;
}

TEST(ServoLoop, RampsTheForceInOverHalfASecond) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  TestEffect push(Eigen::Vector3d(0, 0, 10.0));
  loop.AddEffect(&push);
  for (int k = 1; k <= 700; ++k) {
    loop.Step(0.001);
    const ServoSnapshot s = Last(loop);
    const double expected = 4.0 * std::min(1.0, s.t_s / 0.5);  // armed at t = 0, cap 4 N
    ASSERT_NEAR(s.f_cmd_D_N.norm(), expected, 1e-9) << "tick " << k;
    ASSERT_LE(s.f_cmd_D_N.norm(), 4.0);
  }
}

TEST(ServoLoop, StoppingAVirtualTimeLoopLeavesNoForceOnTheDevice) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  TestEffect push(Eigen::Vector3d(0, 0, 10.0));
  {
    ServoLoop loop(falcon, Config());
    loop.AddEffect(&push);
    loop.StepFor(0.7);
    ASSERT_NEAR(falcon.motor_force_D_N().norm(), 4.0, 1e-9) << "the push should be on, past its ramp";
    loop.Stop();
    EXPECT_EQ(falcon.motor_force_D_N(), Eigen::Vector3d::Zero()) << "Stop left the last force on";
    falcon.WriteForce(Eigen::Vector3d(0, 0, 1.0));  // someone else drives the device now
  }
  // the destructor's Stop after an explicit one must not zero a device another loop drives now
  EXPECT_EQ(falcon.motor_force_D_N(), Eigen::Vector3d(0, 0, 1.0));
}

TEST(ServoLoop, ResumeAfterDisableRampsAgain) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  TestEffect push(Eigen::Vector3d(0, 0, 10.0));
  loop.AddEffect(&push);
  loop.StepFor(1.0);
  EXPECT_NEAR(Last(loop).f_cmd_D_N.norm(), 4.0, 1e-9);
  loop.Send(ServoCommand::Of(ServoCommandType::kDisable));
  loop.Step(0.001);
  EXPECT_EQ(Last(loop).f_cmd_D_N.norm(), 0.0);
  loop.StepFor(0.1);
  loop.Send(ServoCommand::Of(ServoCommandType::kEnable));
  loop.StepFor(0.1);
  EXPECT_NEAR(Last(loop).f_cmd_D_N.norm(), 4.0 * 0.099 / 0.5, 1e-6);
}

// each fault: the tick that sees it writes zero, the device's motors get zero, the state says why
struct FaultCase {
  const char* name;
  ServoFault expected;
};

void ExpectZeroOnThisTick(ServoLoop& loop, SimulatedFalcon& falcon, ServoFault expected) {
  const ServoSnapshot s = Last(loop);
  EXPECT_EQ(s.f_cmd_D_N, Eigen::Vector3d::Zero());
  EXPECT_EQ(falcon.motor_force_D_N(), Eigen::Vector3d::Zero());
  EXPECT_EQ(s.safety.fault, expected) << ServoFaultName(s.safety.fault);
  EXPECT_STRNE(s.safety.reason, "");
}

TEST(ServoLoop, StallZeroesTheForceOnTheLateTick) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  TestEffect push(Eigen::Vector3d(3, 0, 0));
  loop.AddEffect(&push);
  loop.StepFor(0.6);
  ASSERT_NEAR(Last(loop).f_cmd_D_N.norm(), 3.0, 1e-9);
  loop.Step(0.0055);  // 4.5 ms late: tolerated
  EXPECT_NEAR(Last(loop).f_cmd_D_N.norm(), 3.0, 1e-9);
  loop.Step(0.0065);  // 5.5 ms late: fault on this very tick
  ExpectZeroOnThisTick(loop, falcon, ServoFault::kMissedDeadline);
  loop.StepFor(0.1);
  EXPECT_EQ(Last(loop).f_cmd_D_N, Eigen::Vector3d::Zero());  // latched
}

TEST(ServoLoop, EffectExceptionZeroesTheForceOnThatTick) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  TestEffect push(Eigen::Vector3d(3, 0, 0));
  push.throw_at_s = 0.7005;
  loop.AddEffect(&push);
  loop.StepFor(0.700);
  ASSERT_NEAR(Last(loop).f_cmd_D_N.norm(), 3.0, 1e-9);
  loop.Step(0.001);
  ExpectZeroOnThisTick(loop, falcon, ServoFault::kEffectException);
}

TEST(ServoLoop, NanForceAndNanPositionZeroTheForceOnThatTick) {
  {
    SimulatedFalcon falcon;
    ASSERT_TRUE(falcon.Open(nullptr));
    ServoLoop loop(falcon, Config());
    TestEffect push(Eigen::Vector3d(3, 0, 0));
    push.nan_at_s = 0.7005;
    loop.AddEffect(&push);
    loop.StepFor(0.700);
    loop.Step(0.001);
    ExpectZeroOnThisTick(loop, falcon, ServoFault::kNonFiniteForce);
  }
  {
    SimulatedFalconOptions o;
    o.faults.nan_at_s = 0.7005;
    SimulatedFalcon falcon(o);
    ASSERT_TRUE(falcon.Open(nullptr));
    ServoLoop loop(falcon, Config());
    TestEffect push(Eigen::Vector3d(3, 0, 0));
    loop.AddEffect(&push);
    loop.StepFor(0.700);
    ASSERT_NEAR(Last(loop).f_cmd_D_N.norm(), 3.0, 1e-9);
    loop.Step(0.001);
    ExpectZeroOnThisTick(loop, falcon, ServoFault::kNonFiniteState);
  }
}

TEST(ServoLoop, UnplugZeroesTheForceOnThatTick) {
  SimulatedFalconOptions o;
  o.faults.unplug_at_s = 0.7005;
  SimulatedFalcon falcon(o);
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  TestEffect push(Eigen::Vector3d(3, 0, 0));
  loop.AddEffect(&push);
  loop.StepFor(0.700);
  ASSERT_NEAR(Last(loop).f_cmd_D_N.norm(), 3.0, 1e-9);
  loop.Step(0.001);
  ExpectZeroOnThisTick(loop, falcon, ServoFault::kDeviceFault);
  EXPECT_NE(std::string(Last(loop).safety.reason).find("unplugged"), std::string::npos);
  // clearing does not help while the device is gone
  loop.Send(ServoCommand::Of(ServoCommandType::kClearFault));
  loop.StepFor(0.6);
  EXPECT_EQ(Last(loop).safety.fault, ServoFault::kDeviceFault);
  EXPECT_EQ(Last(loop).f_cmd_D_N, Eigen::Vector3d::Zero());
}

TEST(ServoLoop, DroppedSamplesAreToleratedButASilentDeviceFaults) {
  SimulatedFalconOptions o;
  o.faults.drop_probability = 0.05;
  SimulatedFalcon falcon(o);
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  loop.StepFor(2.0);
  EXPECT_EQ(Last(loop).safety.fault, ServoFault::kNone);
  o.faults.drop_probability = 1.0;
  falcon.SetFaults(o.faults);
  loop.StepFor(0.010);
  EXPECT_EQ(Last(loop).safety.fault, ServoFault::kNone);  // 10 misses allowed
  loop.Step(0.001);
  EXPECT_EQ(Last(loop).safety.fault, ServoFault::kDeviceNotResponding);
}

TEST(ServoLoop, StreamedSetpointWatchdog) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  loop.StepFor(0.6);
  // refreshed every 50 ms: the grip is pulled to the set-point and nothing faults
  const Eigen::Vector3d target(0.01, 0.0, 0.0);
  for (int i = 0; i < 20; ++i) {
    loop.Send(ServoCommand::Setpoint(target, 500.0));
    loop.StepFor(0.05);
  }
  ServoSnapshot s = Last(loop);
  EXPECT_EQ(s.safety.fault, ServoFault::kNone) << s.safety.reason << " at " << s.t_s;
  EXPECT_TRUE(s.setpoint_active);
  EXPECT_LT((falcon.true_position_D_m() - target).norm(), 1e-3);
  // then the UI goes quiet: stale once older than 100 ms, zero on that tick
  loop.Send(ServoCommand::Setpoint(target, 500.0));
  loop.StepFor(0.101);  // the last tick saw an age of exactly 100 ms
  EXPECT_EQ(Last(loop).safety.fault, ServoFault::kNone);
  loop.Step(0.001);
  ExpectZeroOnThisTick(loop, falcon, ServoFault::kStaleSetpoint);
  EXPECT_FALSE(Last(loop).setpoint_active);
}

TEST(ServoLoop, EmergencyStopAndClearFault) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  TestEffect push(Eigen::Vector3d(0, 2, 0));
  loop.AddEffect(&push);
  loop.StepFor(0.6);
  loop.Send(ServoCommand::Of(ServoCommandType::kEmergencyStop));
  loop.Step(0.001);
  ExpectZeroOnThisTick(loop, falcon, ServoFault::kEmergencyStop);
  loop.Send(ServoCommand::Of(ServoCommandType::kClearFault));
  loop.Step(0.001);
  EXPECT_EQ(Last(loop).safety.fault, ServoFault::kNone);
  EXPECT_EQ(Last(loop).f_cmd_D_N.norm(), 0.0);  // the ramp starts again from zero
  loop.StepFor(0.25);
  EXPECT_NEAR(Last(loop).f_cmd_D_N.norm(), 2.0, 1e-9);  // 0.25 s into the ramp: half of 4 N > 2 N
}

TEST(ServoLoop, UserCapAndDampingCommands) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  TestEffect push(Eigen::Vector3d(0, 0, 10));
  loop.AddEffect(&push);
  loop.Send(ServoCommand::Value(ServoCommandType::kSetUserForceCap, 2.0));
  loop.StepFor(1.0);
  EXPECT_NEAR(Last(loop).f_cmd_D_N.norm(), 2.0, 1e-9);
  loop.Send(ServoCommand::Value(ServoCommandType::kSetUserForceCap, 50.0));
  loop.Step(0.001);
  EXPECT_NEAR(Last(loop).f_cmd_D_N.norm(), 8.0, 1e-9);  // clamped to the device's 8 N
}

TEST(ServoLoop, WorkspaceWallsPushBackNearTheEdge) {
  SimulatedFalconOptions o;
  o.start_D_m = Eigen::Vector3d(0.049, 0, 0);  // 4.9 cm: past the wall 6 mm inside the 5.08 cm box
  SimulatedFalcon falcon(o);
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoConfig c;
  c.walls = true;
  ServoLoop loop(falcon, c);
  loop.StepFor(0.02);
  ServoSnapshot s = Last(loop);
  EXPECT_EQ(s.safety.fault, ServoFault::kNone) << s.safety.reason;
  EXPECT_LT(s.f_cmd_D_N.x(), 0.0);
  loop.StepFor(1.0);
  EXPECT_LE(falcon.true_position_D_m().x(), 0.0508 - 0.006 + 1e-4);
}

core::ReferenceTrajectory Line(double length_m, double duration_s) {
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(50, 0.0, duration_s);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(50, 3);
  for (int i = 0; i < 50; ++i) {
    const double s = t[i] / duration_s;
    p(i, 1) = length_m * (s * s * s * (10 - 15 * s + 6 * s * s) - 0.5);
  }
  return core::ReferenceTrajectory::FromSamples(t, p);
}

TEST(ServoLoop, GuidesTheFreeGripAlongATrajectoryAndCuesTheOperator) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  ASSERT_TRUE(loop.SetTrajectory(Line(0.06, 2.0)));
  loop.Send(ServoCommand::StartGuidance(core::GuidanceOptions{}));
  double worst = 0.0;
  ServoSnapshot s;
  for (int k = 0; k < 6000; ++k) {
    loop.Step(0.001);
    s = Last(loop);
    if (s.guidance.phase == core::GuidancePhase::kFollow) worst = std::max(worst, s.guidance.error_m);
  }
  EXPECT_EQ(s.guidance.phase, core::GuidancePhase::kDone);
  EXPECT_LT(s.guidance.follow_rms_error_m, 1e-3);
  EXPECT_LT(worst, 2e-3);
  EXPECT_FALSE(s.guidance_gains_clamped);
  EXPECT_LT((falcon.true_position_D_m() - Eigen::Vector3d(0, 0.03, 0)).norm(), 2e-3);
}

TEST(ServoLoop, PaperGainsAreClampedToTheDeviceDampingLimit) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  ASSERT_TRUE(loop.SetTrajectory(Line(0.04, 2.0)));
  core::GuidanceOptions options;
  options.gains = core::PaperPidGains();
  loop.Send(ServoCommand::StartGuidance(options));
  loop.StepFor(5.0);
  const ServoSnapshot s = Last(loop);
  EXPECT_TRUE(s.guidance_gains_clamped);
  EXPECT_LT(s.guidance.follow_rms_error_m, 2e-3);
}

TEST(ServoLoop, AFaultAbortsGuidance) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  ASSERT_TRUE(loop.SetTrajectory(Line(0.04, 2.0)));
  loop.Send(ServoCommand::StartGuidance(core::GuidanceOptions{}));
  loop.StepFor(1.0);
  EXPECT_TRUE(Last(loop).guidance.phase != core::GuidancePhase::kIdle);
  loop.Send(ServoCommand::Of(ServoCommandType::kEmergencyStop));
  loop.Step(0.001);
  EXPECT_EQ(Last(loop).guidance.phase, core::GuidancePhase::kIdle);
}

TEST(ServoLoop, VirtualTimeStatisticsAreExact) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, Config());
  loop.StepFor(1.0);
  const ServoSnapshot s = Last(loop);
  EXPECT_NEAR(s.stats.rate_Hz, 1000.0, 1e-6);
  EXPECT_LT(s.stats.period_error_max_s, 1e-9);
  EXPECT_EQ(s.stats.overruns, 0u);
  loop.Step(0.0035);
  loop.StepFor(0.3);
  const ServoSnapshot after = Last(loop);
  EXPECT_EQ(after.stats.overruns, 1u);
  EXPECT_NEAR(after.stats.period_error_max_s, 0.0025, 1e-9);
}

// the same inputs give bit-identical runs
TEST(ServoLoop, VirtualTimeIsDeterministic) {
  auto run = [] {
    SimulatedFalconOptions o;
    o.seed = 3;
    o.faults.jitter_s = 0.001;
    o.faults.drop_probability = 0.02;
    SimulatedFalcon falcon(o, nullptr);
    falcon.Open(nullptr);
    ServoLoop loop(falcon);
    loop.SetTrajectory(Line(0.05, 1.5));
    loop.Send(ServoCommand::StartGuidance(core::GuidanceOptions{}));
    std::vector<ServoSnapshot> all;
    for (int k = 0; k < 4000; ++k) {
      loop.Step(0.001);
      loop.DrainSnapshots(&all);
    }
    return all;
  };
  const std::vector<ServoSnapshot> a = run(), b = run();
  ASSERT_EQ(a.size(), 4000u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].f_cmd_D_N, b[i].f_cmd_D_N) << i;
    ASSERT_EQ(a[i].device.p_D_m, b[i].device.p_D_m) << i;
  }
}

// property: over random skill models and trajectories, gains (far beyond sane), options and
// injected faults, the force written to the device never exceeds the user cap, the device limit
// or the ramp
TEST(ServoLoop, ForceNeverExceedsTheLimitOverRandomisedRuns) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int run = 0; run < 30; ++run) {
    SimulatedFalconOptions o;
    o.seed = run;
    o.faults.jitter_s = 0.002 * u(rng);
    o.faults.latency_s = 0.01 * u(rng);
    o.faults.drop_probability = 0.02 * u(rng);
    if (u(rng) < 0.3) o.faults.unplug_at_s = 0.5 + 2.0 * u(rng);
    if (u(rng) < 0.3) o.faults.nan_at_s = 0.5 + 2.0 * u(rng);
    o.start_D_m = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 0.09;
    SimulatedFalcon falcon(o);
    ASSERT_TRUE(falcon.Open(nullptr));
    ServoConfig c;
    c.safety.user_cap_N = 0.5 + 6.0 * u(rng);
    ServoLoop loop(falcon, c);
    TestEffect wild(Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 40.0);
    if (u(rng) < 0.3) wild.throw_at_s = 1.0 + 2.0 * u(rng);
    if (u(rng) < 0.3) wild.nan_at_s = 1.0 + 2.0 * u(rng);
    loop.AddEffect(&wild);
    // a random path with a random tube, possibly outside the workspace: the GMR of a random skill
    // model (odd runs) or random samples (even runs)
    const int n = 5 + static_cast<int>(40 * u(rng));
    Eigen::MatrixXd p(n, 3);
    if (run % 2 == 1) {
      core::GaussianMixture model;
      const int k = 1 + static_cast<int>(6 * u(rng));
      model.weights = Eigen::VectorXd::Constant(k, 1.0 / k);
      model.means.resize(k, 4);
      for (int c = 0; c < k; ++c) {
        model.means.row(c) << 3.0 * u(rng), (u(rng) - 0.5) * 0.14, (u(rng) - 0.5) * 0.14, (u(rng) - 0.5) * 0.14;
        Eigen::Matrix4d a = Eigen::Matrix4d::Random() * 0.05;
        model.covariances.push_back(a * a.transpose() + Eigen::Matrix4d::Identity() * 1e-5);
      }
      loop.SetTrajectory(core::ReferenceFromGmr(model, 0.0, 0.5 + 3.0 * u(rng)));
      p.row(0) = model.means.row(0).tail(3);
    } else {
      Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, 0.5 + 3.0 * u(rng));
      std::vector<Eigen::Matrix3d> cov;
      for (int i = 0; i < n; ++i) {
        p.row(i) << (u(rng) - 0.5) * 0.14, (u(rng) - 0.5) * 0.14, (u(rng) - 0.5) * 0.14;
        cov.push_back(Eigen::Matrix3d::Identity() * std::pow(0.01 * u(rng), 2));
      }
      loop.SetTrajectory(core::ReferenceTrajectory::FromSamples(t, p, cov));
    }
    core::GuidanceOptions g;
    g.gains.kp_N_per_m = 10000.0 * u(rng);
    g.gains.kd_Ns_per_m = 100.0 * u(rng);
    g.gains.ki_N_per_m_s = 1000.0 * u(rng);
    g.gains.output_limit_N = 50.0 * u(rng);
    g.assist.enabled = u(rng) < 0.5;
    g.time_scale = 0.3 + 2.0 * u(rng);
    g.gain = 3.0 * u(rng);
    loop.Send(ServoCommand::StartGuidance(g));
    const double limit = std::min(8.0, c.safety.user_cap_N);
    std::vector<ServoSnapshot> all;
    for (int k = 0; k < 4000; ++k) {
      const double r = u(rng);
      if (r < 0.002) loop.Send(ServoCommand::Of(ServoCommandType::kClearFault));
      if (r > 0.998) loop.Send(ServoCommand::Setpoint(p.row(0).transpose() * 3.0, 1e5));
      if (r > 0.4995 && r < 0.5) loop.Step(0.001 + 0.01 * u(rng));  // a stall
      else loop.Step(0.001);
      ASSERT_LE(falcon.motor_force_D_N().norm(), limit + 1e-12) << "run " << run << " tick " << k;
      loop.DrainSnapshots(&all);
    }
    for (const ServoSnapshot& s : all) {
      ASSERT_TRUE(s.f_cmd_D_N.allFinite());
      ASSERT_LE(s.f_cmd_D_N.norm(), s.safety.ramp_gain * limit + 1e-12) << "run " << run << " t " << s.t_s;
    }
  }
}

}  // namespace
}  // namespace hst::dev
