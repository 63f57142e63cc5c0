#include <gtest/gtest.h>

#include <cmath>

#include "core/scripted_expert.h"
#include "core/spin_profiles.h"
#include "devices/spinning/spin_experiment.h"

namespace hst::spin {
namespace {

TEST(SpinTrial, TheSameSeedGivesTheIdenticalTrajectory) {
  SpinModel model;
  const core::SpinParams params;
  const SpinMotion expert = ExpertMotionPlan(model, params);
  const TrialResult a = RunSpin(model, params, expert, 42);
  const TrialResult b = RunSpin(model, params, expert, 42);
  const TrialResult c = RunSpin(model, params, expert, 43);
  ASSERT_EQ(a.trace.samples(), b.trace.samples());
  // bit for bit, not merely close
  EXPECT_TRUE((a.trace.disk_angle_rad.array() == b.trace.disk_angle_rad.array()).all());
  EXPECT_TRUE((a.trace.q_rad.array() == b.trace.q_rad.array()).all());
  EXPECT_TRUE((a.trace.tau_Nm.array() == b.trace.tau_Nm.array()).all());
  EXPECT_EQ(a.outcome.final_deg, b.outcome.final_deg);
  // another seed varies the world (friction, damping) and the sensor noise
  EXPECT_NE(a.outcome.final_deg, c.outcome.final_deg);
}

TEST(SpinTrial, TheScriptedExpertSpinsTheDiskPast180DegreesWithoutCatching) {
  SpinModel model;
  const core::SpinParams params;
  const TrialResult r = RunSpin(model, params, ExpertMotionPlan(model, params), 1);
  EXPECT_TRUE(r.outcome.stable);
  EXPECT_GT(r.outcome.final_deg, 180.0);
  // the thesis' motion: wound up to about -29 deg, released near 209 deg/s
  EXPECT_NEAR(r.trace.disk_angle_rad.minCoeff() * 180 / M_PI, -29.0, 1.5);
  EXPECT_NEAR(r.outcome.release_speed_deg_per_s, 215.0, 15.0);
  // within the motors' and the contact's limits
  EXPECT_LE(r.outcome.peak_torque_Nm, params.gains.torque_limit_Nm);
  EXPECT_LT(r.outcome.max_friction_ratio, 1.0);
  // the disk coasts freely after the release: the fingers are off it
  const int i = static_cast<int>(2.6 / 0.001);
  EXPECT_LT(std::abs(r.trace.f_N(i, 0)) + std::abs(r.trace.f_N(i, 2)), 0.5);
}

TEST(SpinTrial, DemonstrationsHaveTheThesisShapeAndVary) {
  SpinModel model;
  const core::SpinParams params;
  const DemoRecording rec = RecordDemonstrations(model, params, 4, 3);
  ASSERT_EQ(rec.demos.demo_count(), 4);
  EXPECT_EQ(rec.demos.channels, core::SpinChannels());
  for (const core::Demonstration& d : rec.demos.demos) {
    EXPECT_EQ(d.samples(), 3000);
    EXPECT_NEAR(d.input(2999) - d.input(0), 2.999, 1e-9);
    // the measured squeeze is the commanded ~12 N during the wind-up
    EXPECT_NEAR(d.values(1200, 4), 12.0, 2.5);
    EXPECT_NEAR(d.values(1200, 6), 12.0, 2.5);
  }
  // demo to demo: different releases
  EXPECT_NE(rec.outcomes[0].release_speed_deg_per_s, rec.outcomes[1].release_speed_deg_per_s);
  for (const core::TrialOutcome& o : rec.outcomes) EXPECT_GT(o.final_deg, 180.0);
}

TEST(SpinTrial, CoulombBearingFrictionStopsTheDiskByItself) {
  SpinModel model;
  core::SpinParams params;
  params.bearing_friction_Nm = 0.1;
  const TrialResult r = RunSpin(model, params, ExpertMotionPlan(model, params), 1, false);
  // ~omega^2 I / (2 tau_c) after the release, about 214 deg in the feasibility model
  EXPECT_GT(r.outcome.final_deg, 150.0);
  EXPECT_LT(r.outcome.final_deg, 260.0);
  EXPECT_GT(r.outcome.completion_s, 2.0);
}

}  // namespace
}  // namespace hst::spin
