// The thesis' learners on the simulated hand: profiles learned from the scripted expert's
// demonstrations spin the disk, and the fastest one, with a T_a learned by ILC, catches it.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/spin_profiles.h"
#include "devices/spinning/spin_experiment.h"

namespace hst::spin {
namespace {

// one learning run shared by the tests of this file: 4 demos, K = 12 (the study's choice)
const core::SpinLearning& Learned() {
  static const core::SpinLearning learned = [] {
    SpinModel model;
    const core::SpinParams params;
    const DemoRecording rec = RecordDemonstrations(model, params, 4, 3);
    core::SpinLearnOptions o;
    o.K = 12;
    o.sweep = false;
    return core::LearnSpinProfiles(rec.demos, o);
  }();
  return learned;
}

const core::LearnedProfile& Profile(const std::string& method) {
  for (const core::LearnedProfile& p : Learned().profiles)
    if (p.method == method) return p;
  throw std::runtime_error("no profile " + method);
}

TEST(SpinLearning, EveryLearnerGivesAProfileThatSpinsTheDiskPast90Degrees) {
  const core::SpinLearning& l = Learned();
  ASSERT_EQ(l.profiles.size(), 3u);
  EXPECT_EQ(l.K, 12);
  SpinModel model;
  const core::SpinParams params;
  for (const core::LearnedProfile& p : l.profiles) {
    EXPECT_EQ(p.reference.samples(), 3000) << p.method;
    // the profile carries its own phases: a release after the spin, a return after it
    EXPECT_LT(p.reference.timeline.spin_start_s, p.reference.timeline.release_start_s) << p.method;
    EXPECT_LT(p.reference.timeline.release_start_s, p.reference.timeline.return_end_s) << p.method;
    const TrialResult r = RunSpin(model, params, SpinMotion{p.reference, false}, 7, false);
    EXPECT_TRUE(r.outcome.stable) << p.method;
    EXPECT_GT(r.outcome.final_deg, 90.0) << p.method;
    EXPECT_LE(r.outcome.peak_torque_Nm, params.gains.torque_limit_Nm) << p.method;
  }
  // HMM/GMRa takes its angles from GMM/GMR (thesis 3.4.4) and its forces from the forward variable
  const core::LearnedProfile& gmm = Profile("GMM/GMR");
  const core::LearnedProfile& hmm = Profile("HMM/GMRa");
  EXPECT_EQ(hmm.reference.q_rad, gmm.reference.q_rad);
  EXPECT_GT((hmm.reference.f_N - gmm.reference.f_N).cwiseAbs().maxCoeff(), 0.1);
  // both reproduce the squeeze the teacher applied (~12 N) in the middle of the wind-up
  EXPECT_NEAR(hmm.reference.f_N(1200, 0), 12.0, 2.5);
  EXPECT_NEAR(gmm.reference.f_N(1200, 2), 12.0, 2.5);
}

TEST(SpinLearning, CatchingWithTheLearnedProfileAndTheLearnedDelayEndsWithin3Degrees) {
  SpinModel model;
  const core::SpinParams params;
  TruthVision vision(params.vision.noise_sd_deg * M_PI / 180);
  const SpinMotion motion{Profile("HMM/GMRa").reference, false};
  double delay = 0.0;
  const auto history = LearnCatchDelay(model, params, motion, vision, 9, &delay);
  EXPECT_LT(std::abs(history.back().error_deg), 1.5);
  EXPECT_NEAR(delay, 0.125, 0.03);
  for (double target : {90.0, 120.0, 180.0}) {
    const TrialResult r = RunCatch(model, params, motion, vision, target, delay, 31, false);
    EXPECT_TRUE(r.outcome.finished) << target;
    EXPECT_LT(std::abs(r.outcome.error_deg), 3.0) << "target " << target;
  }
}

TEST(SpinLearning, TheComponentSweepReportsEveryCriterion) {
  SpinModel model;
  const core::SpinParams params;
  const DemoRecording rec = RecordDemonstrations(model, params, 2, 4);
  core::SpinLearnOptions o;
  o.kmax = 4;
  o.dtw = o.hmm = false;
  const core::SpinLearning l = core::LearnSpinProfiles(rec.demos, o);
  ASSERT_EQ(l.selection.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const core::CriterionRow& r = l.selection[k];
    EXPECT_EQ(r.K, k + 1);
    // BIC_lambda = -2 log L + lambda nu ln N: below BIC, above -2 log L
    EXPECT_LT(r.bic_lambda, r.bic);
    EXPECT_GT(r.bic_lambda, -2.0 * r.loglik);
  }
  EXPECT_GE(l.chosen.bic_lambda, 1);
  EXPECT_EQ(l.K, l.chosen.bic_lambda);
  ASSERT_EQ(l.profiles.size(), 1u);
  EXPECT_EQ(l.profiles[0].method, "GMM/GMR");
}

TEST(SpinLearning, DemonstrationsWithOtherChannelsAreRejected) {
  core::DemoSet bad;
  bad.channels = {"x", "y", "z"};
  bad.demos.resize(1);
  EXPECT_THROW(core::LearnSpinProfiles(bad, {}), core::InputError);
}

}  // namespace
}  // namespace hst::spin
