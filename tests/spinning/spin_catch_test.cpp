#include <gtest/gtest.h>

#include <cmath>

#include "devices/spinning/spin_experiment.h"

namespace hst::spin {
namespace {

// one ILC run shared by the tests of this file (20 catches)
struct LearnedDelay {
  std::vector<core::IlcIteration> history;
  double delay_s = 0.0;
};

const LearnedDelay& Learned() {
  static const LearnedDelay learned = [] {
    SpinModel model;
    const core::SpinParams params;
    TruthVision vision(params.vision.noise_sd_deg * M_PI / 180);
    LearnedDelay l;
    l.history = LearnCatchDelay(model, params, ExpertMotionPlan(model, params), vision, 5, &l.delay_s);
    return l;
  }();
  return learned;
}

TEST(Catching, IterativeLearningOfTheCatchDelayConverges) {
  const LearnedDelay& l = Learned();
  const core::SpinParams params;
  ASSERT_EQ(static_cast<int>(l.history.size()), params.ilc.iterations);
  // from T_a = 0.05 s the first catch overshoots by ~14 deg; the last ones are within a degree
  EXPECT_GT(l.history.front().error_deg, 5.0);
  for (size_t k = l.history.size() - 3; k < l.history.size(); ++k)
    EXPECT_LT(std::abs(l.history[k].error_deg), 1.0) << "iteration " << k;
  // T_a settles near the feasibility model's ~0.12 s (thesis: 0.129 s)
  EXPECT_NEAR(l.delay_s, 0.12, 0.03);
  EXPECT_NEAR(l.history.back().delay_s, l.delay_s, 0.002);
}

TEST(Catching, WithTheLearnedDelayTheDiskStopsWithin3DegreesOfTheTarget) {
  const double delay = Learned().delay_s;
  SpinModel model;
  const core::SpinParams params;
  TruthVision vision(params.vision.noise_sd_deg * M_PI / 180);
  const SpinMotion expert = ExpertMotionPlan(model, params);
  for (double target : {90.0, 120.0, 180.0}) {
    for (std::uint64_t seed : {11u, 12u}) {
      const TrialResult r = RunCatch(model, params, expert, vision, target, delay, seed, false);
      EXPECT_TRUE(r.outcome.finished) << target;
      EXPECT_LT(std::abs(r.outcome.error_deg), 3.0) << "target " << target << " seed " << seed;
      EXPECT_LT(r.outcome.completion_s, 3.0) << target;
    }
  }
}

TEST(Catching, FingerGaitingReachesTheTargetButTakesLongerThanTheSpin) {
  SpinModel model;
  const core::SpinParams params;
  TruthVision vision(params.vision.noise_sd_deg * M_PI / 180);
  const TrialResult gait = RunGaiting(model, params, vision, 90.0, 21, false);
  EXPECT_TRUE(gait.outcome.finished);
  EXPECT_LT(std::abs(gait.outcome.error_deg), 1.0);
  // force closure: the disk never leaves the fingers, so it never spins fast
  EXPECT_LT(gait.outcome.peak_speed_deg_per_s, 80.0);
  const TrialResult spin = RunCatch(model, params, ExpertMotionPlan(model, params), vision, 90.0,
                                    Learned().delay_s, 21, false);
  EXPECT_GT(gait.outcome.completion_s, 2.0 * spin.outcome.completion_s);
}

}  // namespace
}  // namespace hst::spin
