// GuidanceController on an ideal point mass: phases, gentle approach, tracking, time scaling,
// assist-as-needed and fading.
#include "core/guidance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace hst::core {
namespace {

// a circle of radius 2 cm in the y-z plane, one turn in `duration` seconds, starting at (0, 2 cm, 0)
ReferenceTrajectory Circle(double duration_s, int samples = 200, double tube_sigma_m = 0.0) {
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(samples, 0.0, duration_s);
  Eigen::MatrixXd p(samples, 3);
  std::vector<Eigen::Matrix3d> cov;
  for (int i = 0; i < samples; ++i) {
    const double a = 2 * std::numbers::pi * t[i] / duration_s;
    p.row(i) << 0.0, 0.02 * std::cos(a), 0.02 * std::sin(a);
    if (tube_sigma_m > 0) cov.push_back(Eigen::Matrix3d::Identity() * tube_sigma_m * tube_sigma_m);
  }
  return ReferenceTrajectory::FromSamples(t, p, cov);
}

// a 0.15 kg grip with light friction, driven only by the controller
struct PointMass {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  void Step(const Eigen::Vector3d& f, double dt) {
    for (int i = 0; i < 10; ++i) {
      v += (dt / 10) * (f - 1.5 * v) / 0.15;
      p += (dt / 10) * v;
    }
  }
};

TEST(Guidance, RunsThroughItsPhasesAtTheRightTimes) {
  const ReferenceTrajectory path = Circle(3.0);
  GuidanceController g;
  g.SetTrajectory(&path);
  GuidanceOptions options;
  options.approach_min_s = 0.8;
  options.settle_s = 0.5;
  options.release_s = 0.5;
  ASSERT_TRUE(g.Start(options));
  PointMass grip;
  grip.p = Eigen::Vector3d(0.0, 0.02, 0.0);  // already at the start: the approach takes its minimum
  const double dt = 0.001;
  double t = 0.0;
  double follow_began = -1, release_began = -1, done = -1;
  for (int k = 0; k < 6000; ++k) {
    t += dt;
    const GuidancePhase before = g.status().phase;
    grip.Step(g.Update(t, dt, grip.p), dt);
    const GuidancePhase now = g.status().phase;
    if (before != now && now == GuidancePhase::kFollow) follow_began = t;
    if (before != now && now == GuidancePhase::kRelease) release_began = t;
    if (before != now && now == GuidancePhase::kDone) done = t;
  }
  // first update at t = 1 ms starts the approach
  EXPECT_NEAR(follow_began, 0.001 + 0.8 + 0.5, 1.5e-3);
  EXPECT_NEAR(release_began, follow_began + 3.0, 1.5e-3);
  EXPECT_NEAR(done, release_began + 0.5, 1.5e-3);
  EXPECT_FALSE(g.active());
  EXPECT_EQ(g.Update(t + dt, dt, grip.p), Eigen::Vector3d::Zero());
  EXPECT_STREQ(GuidancePhaseName(GuidancePhase::kSettle), "settle");
}

TEST(Guidance, ApproachIsGentleAndReachesTheStart) {
  const ReferenceTrajectory path = Circle(3.0);
  GuidanceController g;
  g.SetTrajectory(&path);
  GuidanceOptions options;
  options.approach_speed_m_per_s = 0.04;
  ASSERT_TRUE(g.Start(options));
  PointMass grip;
  grip.p = Eigen::Vector3d(0.03, -0.03, -0.02);  // 6 cm away
  const double dt = 0.001;
  double t = 0.0, peak_force = 0.0, first_force = -1;
  while (g.status().phase != GuidancePhase::kFollow) {
    t += dt;
    const Eigen::Vector3d f = g.Update(t, dt, grip.p);
    if (first_force < 0) first_force = f.norm();
    peak_force = std::max(peak_force, f.norm());
    grip.Step(f, dt);
    ASSERT_LT(t, 10.0);
  }
  EXPECT_LT(first_force, 1e-9);  // the set-point starts where the grip is: nothing jumps
  EXPECT_LT(peak_force, 2.5);
  EXPECT_LT((grip.p - path.StartPoint()).norm(), 0.001);
  // 6.4 cm at 4 cm/s mean speed, plus settling
  EXPECT_GT(t, 6.4 / 4.0);
}

TEST(Guidance, TracksTheReferenceClosely) {
  const ReferenceTrajectory path = Circle(4.0);  // 12.6 cm in 4 s, about 3 cm/s
  GuidanceController g;
  g.SetTrajectory(&path);
  ASSERT_TRUE(g.Start(GuidanceOptions{}));
  PointMass grip;
  grip.p = path.StartPoint();
  const double dt = 0.001;
  double t = 0.0;
  while (g.status().phase != GuidancePhase::kRelease) {
    t += dt;
    grip.Step(g.Update(t, dt, grip.p), dt);
    ASSERT_LT(t, 20.0);
  }
  EXPECT_LT(g.status().follow_rms_error_m, 0.5e-3);
  EXPECT_EQ(g.status().progress, 1.0);
}

TEST(Guidance, TimeScaleStretchesTheFollowPhase) {
  const ReferenceTrajectory path = Circle(2.0);
  GuidanceController g;
  g.SetTrajectory(&path);
  GuidanceOptions options;
  options.time_scale = 2.0;
  ASSERT_TRUE(g.Start(options));
  Eigen::Vector3d p = path.StartPoint();
  double t = 0.0, follow_began = -1;
  while (g.status().phase != GuidancePhase::kRelease) {
    t += 0.001;
    g.Update(t, 0.001, p);
    if (follow_began < 0 && g.status().phase == GuidancePhase::kFollow) follow_began = t;
    if (g.status().phase == GuidancePhase::kFollow) {
      // half speed: at elapsed e the reference is at e / 2
      EXPECT_NEAR(g.status().reference_t_s, (t - follow_began) / 2.0, 1e-9);
    }
    ASSERT_LT(t, 20.0);
  }
  EXPECT_NEAR(t - follow_began, 4.0, 1.5e-3);
}

TEST(Guidance, AssistAsNeededIsWeakInsideTheTubeAndFullOutside) {
  const ReferenceTrajectory path = Circle(3.0, 200, 0.004);  // 4 mm tube
  GuidanceController g;
  g.SetTrajectory(&path);
  GuidanceOptions options;
  options.assist.enabled = true;
  options.assist.inside_sigma = 1.0;
  options.assist.outside_sigma = 3.0;
  options.assist.min_gain = 0.05;
  options.assist.tube_floor_m = 0.0;
  options.approach_min_s = 0.01;
  options.settle_s = 0.0;
  ASSERT_TRUE(g.Start(options));
  double t = 0.0;
  Eigen::Vector3d p = path.StartPoint();
  while (g.status().phase != GuidancePhase::kFollow) {
    t += 0.001;
    g.Update(t, 0.001, p);
  }
  // 2 mm off the path (0.5 sigma): min gain
  const ReferencePoint ref = path.At(g.status().reference_t_s + 0.001);
  t += 0.001;
  g.Update(t, 0.001, ref.p_m + Eigen::Vector3d(0.002, 0, 0));
  EXPECT_NEAR(g.status().gain, 0.05, 1e-3);
  EXPECT_NEAR(g.status().tube_distance, 0.5, 0.01);
  // 2 cm off (5 sigma): full gain
  const ReferencePoint ref2 = path.At(g.status().reference_t_s + 0.001);
  t += 0.001;
  g.Update(t, 0.001, ref2.p_m + Eigen::Vector3d(0.02, 0, 0));
  EXPECT_NEAR(g.status().gain, 1.0, 1e-9);
}

TEST(Guidance, TrialGainScalesTheForce) {
  const ReferenceTrajectory path = Circle(3.0);
  const Eigen::Vector3d off = path.StartPoint() + Eigen::Vector3d(0.001, 0, 0);
  Eigen::Vector3d full, faded;
  for (double gain : {1.0, 0.3}) {
    GuidanceController g;
    g.SetTrajectory(&path);
    GuidanceOptions options;
    options.gain = gain;
    options.approach_min_s = 0.01;
    ASSERT_TRUE(g.Start(options));
    g.Update(0.001, 0.001, path.StartPoint());
    Eigen::Vector3d f;
    for (int k = 2; k < 100; ++k) f = g.Update(0.001 * k, 0.001, off);  // settle phase, held off the start
    (gain == 1.0 ? full : faded) = f;
  }
  EXPECT_NEAR(faded.x(), 0.3 * full.x(), 1e-9);
  FadingSchedule schedule{1.0, 0.2, 5};
  EXPECT_DOUBLE_EQ(schedule.GainForTrial(0), 1.0);
  EXPECT_DOUBLE_EQ(schedule.GainForTrial(2), 0.6);
  EXPECT_DOUBLE_EQ(schedule.GainForTrial(4), 0.2);
  EXPECT_DOUBLE_EQ(schedule.GainForTrial(9), 0.2);
}

TEST(Guidance, StopFadesOutAndAbortIsImmediate) {
  const ReferenceTrajectory path = Circle(3.0);
  GuidanceController g;
  g.SetTrajectory(&path);
  ASSERT_TRUE(g.Start(GuidanceOptions{}));
  const Eigen::Vector3d off = Eigen::Vector3d(0.01, 0, 0);
  double t = 0;
  for (int k = 0; k < 300; ++k) g.Update(t += 0.001, 0.001, off);
  g.Stop();
  EXPECT_EQ(g.status().phase, GuidancePhase::kRelease);
  const double f0 = g.Update(t += 0.001, 0.001, off).norm();
  for (int k = 0; k < 250; ++k) g.Update(t += 0.001, 0.001, off);
  const double f_half = g.Update(t += 0.001, 0.001, off).norm();
  EXPECT_LT(f_half, 0.6 * f0);
  for (int k = 0; k < 300; ++k) g.Update(t += 0.001, 0.001, off);
  EXPECT_EQ(g.status().phase, GuidancePhase::kDone);
  ASSERT_TRUE(g.Start(GuidanceOptions{}));
  g.Update(t += 0.001, 0.001, off);
  g.Abort();
  EXPECT_EQ(g.Update(t += 0.001, 0.001, off), Eigen::Vector3d::Zero());
  GuidanceController empty;
  EXPECT_FALSE(empty.Start(GuidanceOptions{}));
}

}  // namespace
}  // namespace hst::core
