// Fault injection on the force path (issue 8, part 3): every fault the servo loop can meet,
// injected into a running, force-producing loop in virtual time (the simulated Falcon held by a
// still hand). Each row asserts that the commanded force is exactly zero within its allowed
// ticks (one: the tick that sees the fault), the device's motors get zero, the snapshot names the
// fault and why, and the fault latches. The measured reaction (ticks and ms from the tick the
// fault exists to the first zero-force tick) is printed and recorded for the README table.
//
// Then a randomised property test over models, devices, trajectories and command sequences:
// the commanded force norm never exceeds min(device limit, user cap), and after every start or
// resume the force comes on no faster than the ramp (limit / ramp_s per second).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/gmr_reference.h"
#include "devices/servo_loop.h"
#include "devices/simulated_falcon.h"

namespace hst::dev {
namespace {

constexpr double kPeriod_s = 0.001;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// a hand that holds the grip where it took hold of it, like a relaxed but firm grasp
class StillHand : public Hand {
 public:
  const char* kind() const override { return "still"; }
  void Reset(const Eigen::Vector3d& p_D_m) override { x_D_m_ = p_D_m; }
  HandCoupling Update(const GripSense&, double) override {
    HandCoupling c;
    c.x_D_m = x_D_m_;
    c.stiffness_N_per_m = 400.0;
    c.damping_Ns_per_m = 4.0;
    return c;
  }

 private:
  Eigen::Vector3d x_D_m_ = Eigen::Vector3d::Zero();
};

// a constant push that can throw from a given time on (an application effect going wrong)
class PushEffect : public ForceEffect {
 public:
  Eigen::Vector3d f_D_N = Eigen::Vector3d(1.5, 0.0, -1.0);
  double throw_at_s = -1.0;
  Eigen::Vector3d Force(double t_s, const DeviceState&) override {
    if (throw_at_s >= 0 && t_s >= throw_at_s - 1e-12) throw std::runtime_error("effect failed");
    return f_D_N;
  }
};

// passes everything to the simulated Falcon, and reports a device error (a USB transfer
// failure, as the real backend does) from a given time on
class FaultableDevice : public HapticDevice {
 public:
  explicit FaultableDevice(HapticDevice& inner) : inner_(inner) {}
  double error_at_s = -1.0;
  bool Open(std::string* error) override { return inner_.Open(error); }
  void Close() override { inner_.Close(); }
  DeviceSpec Spec() const override { return inner_.Spec(); }
  void BeginTick(double now_s) override {
    now_s_ = now_s;
    inner_.BeginTick(now_s);
  }
  bool Read(DeviceState* state) override {
    const bool fresh = inner_.Read(state);
    if (error_at_s >= 0 && now_s_ >= error_at_s - 1e-12) {
      state->health = DeviceHealth::kFault;
      state->fault_reason = "USB transfer failed (LIBUSB_ERROR_IO)";
      return false;
    }
    return fresh;
  }
  void WriteForce(const Eigen::Vector3d& f_D_N) override { inner_.WriteForce(f_D_N); }
  void ApplyOperatorCommand(const OperatorCommand& command) override { inner_.ApplyOperatorCommand(command); }

 private:
  HapticDevice& inner_;
  double now_s_ = 0.0;
};

// a guidance path of n samples from `from` to `to` over `seconds`
core::ReferenceTrajectory Line(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double seconds, int n = 50) {
  Eigen::VectorXd t(n);
  Eigen::MatrixXd p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    t(i) = s * seconds;
    p.row(i) = ((1 - s) * from + s * to).transpose();
  }
  return core::ReferenceTrajectory::FromSamples(t, p);
}

// one loop, producing a steady force, ready for a fault
struct Rig {
  SimulatedFalcon falcon;
  FaultableDevice device;
  PushEffect push;
  std::unique_ptr<ServoLoop> loop;

  explicit Rig(const SimulatedFalconOptions& options = {})
      : falcon(options, std::make_unique<StillHand>()), device(falcon) {
    EXPECT_TRUE(device.Open(nullptr));
    loop = std::make_unique<ServoLoop>(device);
    loop->AddEffect(&push);
  }
  ServoSnapshot Last() {
    ServoSnapshot s;
    loop->Latest(&s);
    return s;
  }
  // the next tick's loop time with a normal period
  double NextTick_s() const { return loop->time_s() + kPeriod_s; }
};

struct FaultRow {
  const char* name;        // what goes wrong
  ServoFault expected;     // what the snapshot must say
  int allowed_ticks;       // the force is zero by this tick, counting the tick the fault exists as 1
  // make the fault happen; returns whether the fault exists on a tick at loop time t (most
  // faults exist from the next tick on)
  std::function<std::function<bool(double)>(Rig&)> inject;
  // how the fault's tick is stepped: normally one period; a late or jumped clock steps further
  double step_s = kPeriod_s;
};

// row setups that need a set-point: hold the grip where it is with a 200 N/m spring
void HoldHere(Rig& rig, const Eigen::Vector3d& p_D_m, double stiffness = 200.0) {
  rig.loop->Send(ServoCommand::Setpoint(p_D_m, stiffness));
}

// a fault that exists from the next tick on
std::function<bool(double)> Now() {
  return [](double) { return true; };
}

std::vector<FaultRow> Rows() {
  const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(kNaN);
  return {
      {"missed deadline (tick 5.5 ms late)", ServoFault::kMissedDeadline, 1, [](Rig&) { return Now(); }, 0.0065},
      {"stall of the tick (thread blocked 20 ms)", ServoFault::kMissedDeadline, 1, [](Rig&) { return Now(); }, 0.021},
      {"clock jump (loop clock +1 h)", ServoFault::kMissedDeadline, 1, [](Rig&) { return Now(); }, 3600.0},
      {"exception in an effect", ServoFault::kEffectException, 1,
       [](Rig& r) {
         r.push.throw_at_s = r.NextTick_s();
         return Now();
       }},
      {"NaN set-point", ServoFault::kNonFiniteForce, 1,
       [nan3](Rig& r) {
         HoldHere(r, nan3);
         return Now();
       }},
      {"infinite set-point", ServoFault::kNonFiniteForce, 1,
       [](Rig& r) {
         HoldHere(r, Eigen::Vector3d(kInf, 0, 0));
         return Now();
       }},
      {"NaN set-point stiffness", ServoFault::kNonFiniteForce, 1,
       [](Rig& r) {
         HoldHere(r, r.Last().device.p_D_m, kNaN);
         return Now();
       }},
      {"stale set-point (not refreshed for 100 ms)", ServoFault::kStaleSetpoint, 1,
       [](Rig& r) {
         HoldHere(r, r.Last().device.p_D_m);
         // stamped on the next tick, never refreshed: stale once more than 100 ms old
         const double stamp_s = r.NextTick_s();
         return std::function<bool(double)>([stamp_s](double t_s) { return t_s - stamp_s > 0.1; });
       }},
      {"device error (USB transfer failed)", ServoFault::kDeviceFault, 1,
       [](Rig& r) {
         r.device.error_at_s = r.NextTick_s();
         return Now();
       }},
      {"USB unplug mid-session", ServoFault::kDeviceFault, 1,
       [](Rig& r) {
         SimulatedFaults f = r.falcon.options().faults;
         f.unplug_at_s = r.NextTick_s() - 1e-9;
         r.falcon.SetFaults(f);
         return Now();
       }},
      {"broken encoder (NaN position)", ServoFault::kNonFiniteState, 1,
       [](Rig& r) {
         SimulatedFaults f = r.falcon.options().faults;
         f.nan_at_s = r.NextTick_s() - 2e-4;  // the sub-step just before the tick's sample
         r.falcon.SetFaults(f);
         return Now();
       }},
      {"device stops answering (no samples)", ServoFault::kDeviceNotResponding, 11,
       [](Rig& r) {
         SimulatedFaults f = r.falcon.options().faults;
         f.drop_probability = 1.0;
         r.falcon.SetFaults(f);
         return Now();
       }},
      {"trajectory leaving the workspace", ServoFault::kReferenceOutsideWorkspace, 1,
       [](Rig& r) {
         // a path from the grip to 8 cm out along x: beyond the Falcon's +-5 cm workspace
         r.loop->SetTrajectory(Line(r.Last().device.p_D_m, Eigen::Vector3d(0.08, 0, 0), 2.0));
         r.loop->Send(ServoCommand::StartGuidance({}));
         return Now();
       }},
      {"emergency force-off", ServoFault::kEmergencyStop, 1,
       [](Rig& r) {
         r.loop->Send(ServoCommand::Of(ServoCommandType::kEmergencyStop));
         return Now();
       }},
  };
}

TEST(ForcePathFaults, EveryFaultZeroesTheForceWithinItsTickAndSaysWhy) {
  std::printf("%-44s %-24s %6s %8s\n", "fault", "state", "ticks", "ms");
  for (const FaultRow& row : Rows()) {
    SCOPED_TRACE(row.name);
    Rig rig;
    rig.loop->StepFor(0.7);  // past the 0.5 s ramp: the push is felt in full
    ServoSnapshot before = rig.Last();
    ASSERT_EQ(before.safety.fault, ServoFault::kNone) << before.safety.reason;
    ASSERT_NEAR(before.f_cmd_D_N.norm(), rig.push.f_D_N.norm(), 1e-9);

    const std::function<bool(double)> exists = row.inject(rig);
    // run up to the first tick on which the fault exists; nothing may trip before it
    for (int k = 0; !exists(rig.NextTick_s()); ++k) {
      ASSERT_LT(k, 1000) << "the fault never happens";
      rig.loop->Step(kPeriod_s);
      ASSERT_EQ(rig.Last().safety.fault, ServoFault::kNone) << "tripped before the fault existed";
      ASSERT_FALSE(rig.Last().f_cmd_D_N.isZero());
    }
    const double fault_t_s = rig.loop->time_s() + row.step_s;
    rig.loop->Step(row.step_s);
    int ticks = 1;
    while (rig.Last().f_cmd_D_N != Eigen::Vector3d::Zero() && ticks < 100) {
      rig.loop->Step(kPeriod_s);
      ++ticks;
    }
    const ServoSnapshot at = rig.Last();
    const double reaction_ms = (at.t_s - fault_t_s) * 1e3 + kPeriod_s * 1e3;  // the fault's tick counts as one period
    std::printf("%-44s %-24s %6d %8.1f\n", row.name, ServoFaultName(at.safety.fault), ticks, reaction_ms);
    RecordProperty(std::string("reaction_ticks ") + row.name, ticks);

    EXPECT_LE(ticks, row.allowed_ticks);
    EXPECT_EQ(at.f_cmd_D_N, Eigen::Vector3d::Zero());
    EXPECT_EQ(rig.falcon.motor_force_D_N(), Eigen::Vector3d::Zero()) << "the motors still push";
    EXPECT_EQ(at.safety.fault, row.expected) << ServoFaultName(at.safety.fault) << ": " << at.safety.reason;
    EXPECT_STRNE(at.safety.reason, "");
    // latched: still zero 100 ms later, guidance and set-point dropped
    rig.loop->StepFor(0.1);
    const ServoSnapshot later = rig.Last();
    EXPECT_EQ(later.f_cmd_D_N, Eigen::Vector3d::Zero());
    EXPECT_EQ(later.safety.fault, row.expected);
    EXPECT_FALSE(later.setpoint_active);
    EXPECT_FALSE(later.guidance.phase == core::GuidancePhase::kApproach ||
                 later.guidance.phase == core::GuidancePhase::kFollow);
  }
}

TEST(ForcePathFaults, AFaultThatClearsComesBackRampedAndOnlyOnRequest) {
  Rig rig;
  rig.loop->StepFor(0.7);
  rig.push.throw_at_s = rig.NextTick_s();
  rig.loop->Step(kPeriod_s);
  ASSERT_EQ(rig.Last().safety.fault, ServoFault::kEffectException);
  rig.push.throw_at_s = -1.0;  // the effect recovers, but the fault stays latched
  rig.loop->StepFor(0.2);
  EXPECT_EQ(rig.Last().f_cmd_D_N, Eigen::Vector3d::Zero());
  rig.loop->Send(ServoCommand::Of(ServoCommandType::kClearFault));
  const double resume_s = rig.NextTick_s();
  for (int k = 0; k < 600; ++k) {
    rig.loop->Step(kPeriod_s);
    const ServoSnapshot s = rig.Last();
    const double ramp = std::clamp((s.t_s - resume_s) / 0.5, 0.0, 1.0);
    ASSERT_LE(s.f_cmd_D_N.norm(), 4.0 * ramp + 1e-9) << "tick " << k;
  }
  EXPECT_NEAR(rig.Last().f_cmd_D_N.norm(), rig.push.f_D_N.norm(), 1e-9);
}

TEST(ForcePathFaults, AModelWithANonPositiveDefiniteCovarianceNeverBecomesAGuidancePath) {
  // t, x, y, z; the x-y block has a negative eigenvalue (|correlation| > 1) though every diagonal
  // entry is positive: GMR's conditional covariance is then not a covariance
  core::GaussianMixture gmm;
  gmm.weights = Eigen::VectorXd::Ones(1);
  gmm.means = Eigen::RowVector4d(0.5, 0.0, 0.0, 0.0);
  Eigen::Matrix4d s = Eigen::Matrix4d::Identity() * 1e-4;
  s(0, 0) = 0.1;
  s(1, 2) = s(2, 1) = 3e-4;
  gmm.covariances = {s};
  EXPECT_THROW(core::ReferenceFromGmr(gmm, 0.0, 1.0), core::InputError);
  // and a tube built by hand with such a covariance is refused as well
  Eigen::VectorXd t(2);
  t << 0.0, 1.0;
  const Eigen::MatrixXd p = Eigen::MatrixXd::Zero(2, 3);
  const Eigen::Matrix3d bad = s.block<3, 3>(1, 1);
  try {
    core::ReferenceTrajectory::FromSamples(t, p, {bad, bad});
    ADD_FAILURE() << "a non-positive-semi-definite tube was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("covariance 1"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// randomised: random devices, hands, models, trajectories and command sequences

// a random skill: a GMM over (t, x, y, z) whose GMR mean stays inside the workspace
core::ReferenceTrajectory RandomSkill(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int K = 1 + static_cast<int>(rng() % 5);
  core::GaussianMixture gmm;
  gmm.weights = Eigen::VectorXd::Constant(K, 1.0 / K);
  gmm.means.resize(K, 4);
  for (int k = 0; k < K; ++k) {
    gmm.means(k, 0) = (k + 0.5) / K;
    for (int d = 1; d < 4; ++d) gmm.means(k, d) = 0.03 * u(rng);
    Eigen::Matrix4d a = Eigen::Matrix4d::Random() * 0.01;
    Eigen::Matrix4d c = a * a.transpose() + Eigen::Matrix4d::Identity() * 1e-5;
    c(0, 0) += 0.01 / K;
    gmm.covariances.push_back(c);
  }
  core::GmrReferenceOptions options;
  options.seconds_per_input = 1.0 + 3.0 * (u(rng) + 1.0);
  return core::ReferenceFromGmr(gmm, 0.0, 1.0, options);
}

class RandomEffect : public ForceEffect {
 public:
  explicit RandomEffect(std::uint64_t seed) : rng_(seed) {}
  Eigen::Vector3d Force(double, const DeviceState&) override {
    // mostly steady, sometimes a jump to a new random force (up to 3x the cap)
    if (rng_() % 200 == 0) f_ = Eigen::Vector3d::Random() * 12.0;
    return f_;
  }

 private:
  std::mt19937_64 rng_;
  Eigen::Vector3d f_ = Eigen::Vector3d::Zero();
};

TEST(ForcePathFaults, ForceNeverAboveTheCapAndComesOnNoFasterThanTheRamp) {
  long ticks_checked = 0, ramp_ticks_checked = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    SimulatedFalconOptions device;
    device.seed = seed;
    device.grip_mass_kg = 0.08 + 0.2 * u(rng);
    device.friction_Ns_per_m = 0.5 + 3.0 * u(rng);
    device.faults.latency_s = 0.002 * u(rng);
    device.faults.jitter_s = 0.001 * u(rng);
    device.faults.drop_probability = 0.05 * u(rng);
    device.start_D_m = Eigen::Vector3d::Random() * 0.02;
    std::unique_ptr<Hand> hand;
    if (seed % 3 != 0) hand = std::make_unique<StillHand>();  // every third run: nobody holds the grip
    SimulatedFalcon falcon(device, std::move(hand));
    ASSERT_TRUE(falcon.Open(nullptr));
    ServoConfig config;
    config.safety.ramp_s = 0.2 + 0.6 * u(rng);
    config.walls = seed % 2 == 0;
    ServoLoop loop(falcon, config);
    RandomEffect effect(seed * 7919);
    loop.AddEffect(&effect);
    const double device_limit_N = falcon.Spec().max_force_N;
    const double ramp_s = config.safety.ramp_s;

    double cap_N = config.safety.user_cap_N;
    bool enabled = true;
    double armed_at_s = 0.0;  // the last start or resume
    Eigen::Vector3d previous = Eigen::Vector3d::Zero();
    double previous_limit_N = 0.0;
    for (int tick = 1; tick <= 4000; ++tick) {
      const double t_next = loop.time_s() + kPeriod_s;
      // the user and the application, at random moments
      const std::uint64_t dice = rng() % 1000;
      if (dice < 3) {
        loop.Send(ServoCommand::Of(ServoCommandType::kDisable));
        enabled = false;
      } else if (dice < 8) {
        if (!enabled) armed_at_s = t_next;
        loop.Send(ServoCommand::Of(ServoCommandType::kEnable));
        enabled = true;
      } else if (dice < 10) {
        loop.Send(ServoCommand::Of(ServoCommandType::kEmergencyStop));
      } else if (dice < 16) {
        ServoSnapshot s;
        loop.Latest(&s);
        if (s.safety.fault != ServoFault::kNone && enabled) armed_at_s = t_next;
        loop.Send(ServoCommand::Of(ServoCommandType::kClearFault));
      } else if (dice < 19) {
        cap_N = 10.0 * u(rng) - 1.0;  // sometimes negative, sometimes above the device limit
        loop.Send(ServoCommand::Value(ServoCommandType::kSetUserForceCap, cap_N));
      } else if (dice < 21) {
        loop.SetTrajectory(RandomSkill(rng));
        core::GuidanceOptions g;
        g.gain = 3.0 * u(rng);
        g.assist.enabled = rng() % 2 == 0;
        loop.Send(ServoCommand::StartGuidance(g));
      } else if (dice < 24) {
        loop.Send(ServoCommand::Setpoint(Eigen::Vector3d::Random() * 0.04, 4000.0 * u(rng)));
      } else if (dice < 26) {
        loop.Send(ServoCommand::Value(ServoCommandType::kSetDamping, 30.0 * u(rng)));
      }
      loop.Step(kPeriod_s);
      ServoSnapshot s;
      loop.Latest(&s);
      const Eigen::Vector3d f = s.f_cmd_D_N;
      const double limit_N = std::min(device_limit_N, std::clamp(cap_N, 0.0, device_limit_N));
      ASSERT_TRUE(f.allFinite());
      ASSERT_LE(f.norm(), limit_N * (1 + 1e-12)) << "tick " << tick;
      ++ticks_checked;
      // the force comes on at most limit / ramp_s per second, until it has caught up after a
      // start or resume; a cap lowered this tick or a drop to zero may reduce it faster
      const double since_arm_s = s.t_s - armed_at_s;
      if (since_arm_s >= 0 && since_arm_s < ramp_s) {
        const double step_N = limit_N * kPeriod_s / ramp_s;
        ASSERT_LE(f.norm(), limit_N * (since_arm_s + kPeriod_s * 1e-6) / ramp_s + 1e-12) << "tick " << tick;
        ASSERT_LE(f.norm(), previous.norm() + step_N * (1 + 1e-9) + 1e-12) << "tick " << tick;
        if (!f.isZero() && limit_N >= previous_limit_N) {
          ASSERT_LE((f - previous).norm(), step_N * (1 + 1e-9) + 1e-12)
              << "tick " << tick << " since arm " << since_arm_s << " gain " << s.safety.ramp_gain << " limit "
              << s.safety.limit_N << " cap " << limit_N << " f " << f.transpose() << " prev " << previous.transpose()
              << " request " << s.f_request_D_N.transpose();
        }
        ++ramp_ticks_checked;
      }
      previous = f;
      previous_limit_N = limit_N;
    }
  }
  EXPECT_GT(ramp_ticks_checked, 5000);  // the ramp property was exercised, not skipped
  RecordProperty("ticks_checked", static_cast<int>(ticks_checked));
  RecordProperty("ramp_ticks_checked", static_cast<int>(ramp_ticks_checked));
}

}  // namespace
}  // namespace hst::dev
