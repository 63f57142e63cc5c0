// The simulated operators through the servo loop: the expert performs what it was given, the
// novice follows guidance, learns from it, and its unguided attempts improve with practice.
// These are properties of the simulator (its stated model), not claims about people.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "devices/expert_hand.h"
#include "devices/novice_hand.h"
#include "devices/simulated_falcon.h"
#include "tests/devices/operator_test_support.h"

namespace hst::dev {
namespace {

using testing::GuidedTrial;
using testing::NormalisedRms;
using testing::PerformedTrial;
using testing::TestGesture;
using testing::Trace;

TEST(ExpertHand, PerformsTheGivenPathsHoldingTheRecordButton) {
  std::vector<core::ReferenceTrajectory> performances = {TestGesture(3.0), TestGesture(2.5, {0.003, 0, -0.002})};
  SimulatedFalcon falcon(SimulatedFalconOptions{}, std::make_unique<ExpertHand>(performances));
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon);
  for (int i = 0; i < 2; ++i) {
    const Trace trace = PerformedTrial(loop, i);
    // the button spans the movement plus 0.15 s either side
    EXPECT_NEAR(trace.duration_s(), performances[i].duration_s() + 0.3, 0.01) << i;
    // the grip follows the intended path closely: firm hand, light grip
    Trace moving;
    for (std::size_t k = 0; k < trace.t_s.size(); ++k) {
      if (trace.t_s[k] - trace.t_s.front() >= 0.15 && trace.t_s.back() - trace.t_s[k] >= 0.15) {
        moving.t_s.push_back(trace.t_s[k]);
        moving.p_D_m.push_back(trace.p_D_m[k]);
      }
    }
    EXPECT_LT(NormalisedRms(moving, performances[i]), 1.5e-3) << i;
  }
  EXPECT_EQ(static_cast<ExpertHand*>(falcon.hand())->completed(), 2);
}

// a novice on the simulated Falcon with the servo loop, guided along the test gesture
struct NoviceRig {
  explicit NoviceRig(const std::string& profile, std::uint64_t seed) {
    NoviceProfile p;
    EXPECT_TRUE(NoviceProfileByName(profile, &p));
    auto hand = std::make_unique<NoviceHand>(p, seed);
    novice = hand.get();
    falcon = std::make_unique<SimulatedFalcon>(SimulatedFalconOptions{}, std::move(hand));
    falcon->Open(nullptr);
    loop = std::make_unique<ServoLoop>(*falcon);
    loop->SetTrajectory(TestGesture());
    loop->StepFor(0.6);
  }
  void SetEyes(bool open) {
    OperatorCommand c;
    c.type = OperatorCommandType::kSetCondition;
    c.eyes_open = open;
    loop->Send(ServoCommand::Operator(c));
    loop->Step(0.001);
  }
  NoviceHand* novice = nullptr;
  std::unique_ptr<SimulatedFalcon> falcon;
  std::unique_ptr<ServoLoop> loop;
};

TEST(NoviceHand, IsGuidedAlongThePathWithoutOscillating) {
  const core::ReferenceTrajectory gesture = TestGesture();
  for (const NoviceProfile& profile : NoviceProfiles()) {
    SCOPED_TRACE(profile.name);
    NoviceRig rig(profile.name, 1);
    const Trace trace = GuidedTrial(*rig.loop);
    std::printf("%-8s guided: RMS %.2f mm\n", profile.name.c_str(), 1e3 * NormalisedRms(trace, gesture));
    EXPECT_LT(NormalisedRms(trace, gesture), 4e-3);
    // the force stays well inside the cap: the novice yields instead of fighting
    double peak = 0.0;
    for (const auto& f : trace.f_D_N) peak = std::max(peak, f.norm());
    EXPECT_LT(peak, 4.0);
    // released, the hand and grip come to rest instead of ringing
    rig.loop->StepFor(1.0);
    EXPECT_LT(rig.falcon->true_velocity_D_m_per_s().norm(), 1e-3);
    EXPECT_EQ(rig.novice->practice_trials(), 1);
  }
}

TEST(NoviceHand, UnguidedAttemptsImproveWithPractice) {
  const core::ReferenceTrajectory gesture = TestGesture();
  double before_sum = 0, after_one_sum = 0, after_eight_sum = 0;
  for (const NoviceProfile& profile : NoviceProfiles()) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      NoviceRig rig(profile.name, seed);
      const double before = NormalisedRms(PerformedTrial(*rig.loop), gesture);
      GuidedTrial(*rig.loop);
      const double after_one = NormalisedRms(PerformedTrial(*rig.loop), gesture);
      for (int i = 0; i < 7; ++i) GuidedTrial(*rig.loop);
      const double after_eight = NormalisedRms(PerformedTrial(*rig.loop), gesture);
      EXPECT_EQ(rig.novice->practice_trials(), 8);
      EXPECT_EQ(rig.novice->attempts(), 3);
      before_sum += before;
      after_one_sum += after_one;
      after_eight_sum += after_eight;
      std::printf("%-8s seed %d: before %.1f mm, after 1 trial %.1f mm, after 8 trials %.1f mm\n",
                  profile.name.c_str(), static_cast<int>(seed), 1e3 * before, 1e3 * after_one, 1e3 * after_eight);
    }
  }
  EXPECT_LT(after_one_sum, 0.5 * before_sum);
  EXPECT_LT(after_eight_sum, 0.8 * after_one_sum);
}

TEST(NoviceHand, EyesOpenPracticeBeatsEyesClosedPractice) {
  const core::ReferenceTrajectory gesture = TestGesture();
  double open_sum = 0, closed_sum = 0;
  for (const NoviceProfile& profile : NoviceProfiles()) {
    for (bool eyes_open : {true, false}) {
      NoviceRig rig(profile.name, 11);
      rig.SetEyes(eyes_open);
      for (int i = 0; i < 4; ++i) GuidedTrial(*rig.loop);
      double sum = 0;
      for (int i = 0; i < 3; ++i) sum += NormalisedRms(PerformedTrial(*rig.loop), gesture);
      (eyes_open ? open_sum : closed_sum) += sum;
    }
  }
  EXPECT_LT(open_sum, closed_sum);
}

TEST(NoviceHand, ProfilesAreSevenDistinctNoviceKinds) {
  ASSERT_EQ(NoviceProfiles().size(), 7u);
  NoviceProfile p;
  EXPECT_TRUE(NoviceProfileByName("visual", &p));
  EXPECT_FALSE(NoviceProfileByName("expert", &p));
  // the same profile with another seed is another novice
  NoviceRig a("average", 1), b("average", 2);
  GuidedTrial(*a.loop);
  GuidedTrial(*b.loop);
  EXPECT_NE(a.novice->memory()[50], b.novice->memory()[50]);
}

}  // namespace
}  // namespace hst::dev
