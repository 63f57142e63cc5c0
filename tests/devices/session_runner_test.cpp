// Trainee trials on the simulated Falcon in virtual time: guided and unguided trials are recorded
// and scored; the scripted novice's practice shows in its scores (a property of the simulator,
// devices/novice_hand.h, measured through the whole pipeline); sessions are stored as they run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "core/csv_io.h"
#include "core/skill_lookup.h"
#include "core/trainee_store.h"
#include "devices/device_factory.h"
#include "devices/session_runner.h"

namespace hst::dev {
namespace {

const core::SkillModel& Skill() {
  static const core::SkillModel model = [] {
    core::CsvReadOptions csv;
    csv.input_column = "t";
    csv.channels = {"x", "y", "z"};
    return core::TrainSkill(core::ReadDemoSet(std::string(HST_ASSETS_DIR) + "/skills/pull-left-right-forward/demos.csv", csv),
                            core::PaperSkillTraining())
        .model;
  }();
  return model;
}

std::unique_ptr<HapticDevice> Open(const std::string& spec) {
  DeviceFactoryOptions f;
  f.assets_dir = HST_ASSETS_DIR;
  auto device = MakeDevice(spec, f);
  std::string error;
  EXPECT_TRUE(device->Open(&error)) << error;
  return device;
}

SessionRunnerOptions Fast() {
  SessionRunnerOptions o;
  o.countdown_s = 0.5;
  return o;
}

TEST(SessionRunner, TheFalconAloneTracesTheReproductionAtTheDemonstratedSpeed) {
  auto falcon = Open("sim");
  SessionRunner runner(*falcon, Skill(), Fast());
  std::vector<TrialStage> stages;
  const TrialRun run = runner.RunTraining({}, [&](const TrialProgress& p) {
    if (stages.empty() || stages.back() != p.stage) stages.push_back(p.stage);
    return true;
  });
  ASSERT_TRUE(run.ok) << run.error;
  // moved to the start, counted down, guided, released, in that order
  ASSERT_GE(stages.size(), 4u);
  EXPECT_EQ(stages[0], TrialStage::kMovingToStart);
  EXPECT_EQ(stages[1], TrialStage::kCountdown);
  EXPECT_EQ(stages[2], TrialStage::kGuiding);
  EXPECT_EQ(stages[3], TrialStage::kReleasing);
  EXPECT_LT(*run.guidance_error_m, 0.5e-3);
  EXPECT_NEAR(run.score.duration, *Skill().expected_duration, 0.05);  // the demonstrated speed
  // the score compares the smoothed 40-sample trial with the GMR mean: the even smoothing window's
  // half-sample lag (README, Preprocessing) costs about 2 mm even on a perfect trace
  EXPECT_LT(run.score.rmse, 3e-3);
  // 100 Hz samples of the follow phase
  EXPECT_NEAR(run.trajectory.samples(), 100 * *Skill().expected_duration, 3);
  // as close to the model as the teacher's own demos (within a few nats per point)
  EXPECT_GT(run.score.loglik_mean, *Skill().expected_loglik_mean - 3.0);
}

TEST(SessionRunner, AGuidedTrialScoresHigherThanAnUnguidedOneBeforePractice) {
  auto novice = Open("sim:novice:average:7");
  SessionRunner runner(*novice, Skill(), Fast());
  const TrialRun before = runner.RunPlayback(0);
  ASSERT_TRUE(before.ok) << before.error;
  const TrialRun guided = runner.RunTraining({});
  ASSERT_TRUE(guided.ok) << guided.error;
  EXPECT_GT(guided.score.loglik_mean, before.score.loglik_mean + 5.0);
  EXPECT_LT(guided.score.rmse, 0.3 * before.score.rmse);
  EXPECT_EQ(guided.gain, 1.0);
  EXPECT_EQ(before.gain, 0.0);
}

TEST(SessionRunner, PracticeImprovesTheUnguidedScore) {
  // a property of the scripted novice: its memory sharpens and its motor noise falls with practice
  auto novice = Open("sim:novice:average:11");
  SessionRunner runner(*novice, Skill(), Fast());
  const TrialRun before = runner.RunPlayback(0);
  ASSERT_TRUE(before.ok) << before.error;
  ASSERT_TRUE(runner.RunTraining({}).ok);
  const TrialRun after_one = runner.RunPlayback(1);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(runner.RunTraining({}).ok);
  double after_six = 0.0, rmse_six = 0.0;
  for (int i = 0; i < 3; ++i) {
    const TrialRun r = runner.RunPlayback(2 + i);
    ASSERT_TRUE(r.ok) << r.error;
    after_six += r.score.loglik_mean / 3;
    rmse_six += r.score.rmse / 3;
  }
  ASSERT_TRUE(after_one.ok) << after_one.error;
  EXPECT_GT(after_one.score.loglik_mean, before.score.loglik_mean);
  EXPECT_GT(after_six, after_one.score.loglik_mean - 1.0);
  EXPECT_LT(rmse_six, before.score.rmse);
}

TEST(SessionRunner, EyesOpenPracticeBeatsEyesClosedPractice) {
  // the scripted novice perceives the guided path less precisely with eyes closed
  double open = 0.0, closed = 0.0;
  int n = 0;
  for (const std::string profile : {"average", "quick", "slow"}) {
    for (const bool eyes_open : {true, false}) {
      auto novice = Open("sim:novice:" + profile + ":5");
      SessionRunner runner(*novice, Skill(), Fast());
      runner.SetCondition(eyes_open ? core::SessionCondition::kEyesOpen : core::SessionCondition::kEyesClosed);
      for (int i = 0; i < 4; ++i) ASSERT_TRUE(runner.RunTraining({}).ok);
      for (int i = 0; i < 3; ++i) {
        const TrialRun r = runner.RunPlayback(i);
        ASSERT_TRUE(r.ok) << r.error;
        (eyes_open ? open : closed) += r.score.loglik_mean;
      }
    }
    ++n;
  }
  EXPECT_GT(open / (3 * n), closed / (3 * n));
}

TEST(SessionRunner, NobodyAtTheGripMeansNoAttempt) {
  auto falcon = Open("sim");
  SessionRunnerOptions o = Fast();
  o.attempt_start_timeout_s = 2.0;
  SessionRunner runner(*falcon, Skill(), o);
  const TrialRun run = runner.RunPlayback(0);
  EXPECT_FALSE(run.ok);
  EXPECT_NE(run.error.find("centre button"), std::string::npos) << run.error;
}

TEST(SessionRunner, ACancelledTrialIsNotScored) {
  auto novice = Open("sim:novice:average");
  SessionRunner runner(*novice, Skill(), Fast());
  const TrialRun run = runner.RunTraining({}, [](const TrialProgress& p) { return p.stage != TrialStage::kGuiding; });
  EXPECT_FALSE(run.ok);
  EXPECT_EQ(run.error, "cancelled");
  // the loop is usable afterwards
  EXPECT_TRUE(runner.RunTraining({}).ok);
}

TEST(SessionRunner, AStoredSessionWritesEveryTrialAndCompletes) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("hst_session_runner_" + std::to_string(::getpid()));
  fs::remove_all(root);
  core::TraineeStore store(root.string());
  core::SessionPlan plan;
  plan.skill = "pull-left-right-forward";
  plan.condition = core::SessionCondition::kEyesClosed;
  plan.trials = 3;
  plan.schedule.kind = core::ScheduleKind::kFading;
  plan.schedule.fading = {1.0, 0.5, 3};
  core::SessionRecord session = store.CreateSession("gus", plan, Skill());
  auto novice = Open("sim:novice:relaxed:3");
  SessionRunner runner(*novice, Skill(), Fast());
  int seen = 0;
  const std::string error = RunStoredSession(store, &session, runner, [&](const core::TrialRecord& t) {
    // on disk before the next trial starts
    EXPECT_EQ(store.LoadSession("gus", session.id).trials.size(), static_cast<std::size_t>(t.index + 1));
    ++seen;
    return true;
  });
  EXPECT_EQ(error, "");
  EXPECT_EQ(seen, 3);
  const core::SessionRecord back = store.LoadSession("gus", session.id);
  EXPECT_TRUE(back.complete);
  ASSERT_EQ(back.trials.size(), 3u);
  EXPECT_DOUBLE_EQ(back.trials[0].gain, 1.0);
  EXPECT_DOUBLE_EQ(back.trials[1].gain, 0.75);
  EXPECT_DOUBLE_EQ(back.trials[2].gain, 0.5);
  // the stored trajectory reproduces the stored score
  const core::Demonstration d = store.LoadTrialTrajectory("gus", session.id, back.trials[2]);
  EXPECT_NEAR(core::ScoreTrial(store.LoadSessionModel("gus", session.id), d).loglik_mean, back.trials[2].score.loglik_mean,
              1e-9);
  fs::remove_all(root);
}

}  // namespace
}  // namespace hst::dev
