// Trainee mode through its real panels, with no renderer: trainees are created with validated
// names, a bundled skill is picked with its model, a guided eyes-closed session on the simulated
// novice blanks the view and stores scored trials that reach the history chart, cancel leaves the
// forces at zero and the session resumable, the force-off ends a session, and a corrupt session
// file is reported and skipped in the history pane.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include "core/skill_lookup.h"
#include "core/trainee_store.h"
#include "tests/ui/null_host.h"
#include "ui/teacher_controller.h"
#include "ui/trainee_controller.h"
#include "ui/trainee_scene.h"

namespace hst::ui {
namespace {

namespace fs = std::filesystem;
using test::NullHost;

constexpr const char* kSkill = "pull-left-right-forward";

class TraineeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / ("hst_trainee_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  AppState Initial(const std::string& device, int trials = 2) const {
    AppState s;
    s.screen = Screen::kTrainee;
    s.workspace_dir = root_.string();
    s.assets_dir = HST_ASSETS_DIR;
    s.start_device = device;
    s.trainee.skill.name = kSkill;
    s.trainee.settings.trials = trials;
    return s;
  }
  static void CreateTrainee(NullHost& h, const std::string& name) {
    h.driver().Click("trainee.new");
    h.driver().Frames(2);  // the field takes the keyboard
    h.driver().Type(name);
    h.driver().Press({Key::kEnter});
  }
  // frames until pred holds, at most max_s simulated seconds; true when it held
  template <typename Pred>
  static bool RunUntil(NullHost& h, Pred pred, double max_s) {
    for (int i = 0; i < static_cast<int>(max_s * 60); ++i) {
      if (pred(h.state())) return true;
      h.driver().Frames(1);
    }
    return pred(h.state());
  }
  static bool Running(const AppState& s) { return s.trainee.run.stage == RunStage::kRunning; }
  fs::path root_;
};

TEST_F(TraineeTest, ATraineeIsCreatedWithAValidatedNameAndPicked) {
  NullHost h(Initial(""));
  EXPECT_TRUE(h.state().trainee.trainees.empty());
  EXPECT_TRUE(h.driver().Item("trainee.start").disabled) << "no trainee yet";
  CreateTrainee(h, "../../escape");
  EXPECT_NE(h.state().status.text.find("trainee name"), std::string::npos) << h.state().status.text;
  EXPECT_EQ(h.state().status.severity, Severity::kError);
  EXPECT_FALSE(fs::exists(root_.parent_path() / "escape"));
  EXPECT_TRUE(h.state().trainee.trainee.empty());
  CreateTrainee(h, "ann");
  EXPECT_EQ(h.state().trainee.trainee, "ann");
  EXPECT_TRUE(fs::exists(root_ / "trainees" / "ann" / "profile.json"));
  CreateTrainee(h, "bob");
  EXPECT_EQ(h.state().trainee.trainees, (std::vector<std::string>{"ann", "bob"}));
  // the picker goes back to the first one
  h.driver().Click("trainee.pick");
  h.driver().Click("trainee.pick.ann");
  EXPECT_EQ(h.state().trainee.trainee, "ann");
  CreateTrainee(h, "ann");
  EXPECT_NE(h.state().status.text.find("ann"), std::string::npos) << "an existing trainee is not overwritten";
  EXPECT_EQ(h.state().status.severity, Severity::kError);
}

TEST_F(TraineeTest, PickingABundledSkillShowsItsModelAndTheGmrPreview) {
  NullHost h(Initial(""));
  const TraineeState& t = h.state().trainee;
  ASSERT_GE(t.skills.size(), 2u);
  h.driver().Click("trainee.skill");
  h.driver().Click("trainee.skill.lift-push-lower-return");
  EXPECT_EQ(t.skill.name, "lift-push-lower-return");
  ASSERT_TRUE(t.skill.model) << t.skill.error;
  EXPECT_GE(t.skill.model->K(), 2);
  EXPECT_EQ(t.skill.demos, 5);
  EXPECT_NE(t.skill.source.find("lift-push-lower-return"), std::string::npos) << t.skill.source;
  EXPECT_FALSE(t.skill.reproduction.empty());
  EXPECT_TRUE(t.skill.model->expected_loglik_mean.has_value());
  for (const char* name : {"trainee.gmr", "trainee.gmr.series.x", "trainee.gmr.series.z", "trainee.skill_summary"})
    EXPECT_TRUE(h.driver().Exists(name)) << name;
  // the target tube in the idle 3-D view, no attempt yet
  const SceneDescription scene = TraineeScene(h.state());
  ASSERT_EQ(scene.tubes.size(), 1u);
  EXPECT_EQ(scene.tubes[0].mean_D_m.size(), static_cast<std::size_t>(t.skill.reproduction.t_s.size()));
  EXPECT_TRUE(scene.polylines.empty());
}

TEST_F(TraineeTest, AGuidedEyesClosedSessionBlanksTheViewAndStoresScoredTrials) {
  NullHost h(Initial("sim:novice:average", 2));
  ASSERT_TRUE(h.state().device.connected) << h.state().device.error;
  CreateTrainee(h, "ann");
  h.driver().Click("trainee.condition.eyes-closed");
  EXPECT_EQ(h.state().trainee.settings.condition, core::SessionCondition::kEyesClosed);
  ASSERT_FALSE(h.driver().Item("trainee.start").disabled);
  h.driver().Click("trainee.start");
  ASSERT_TRUE(Running(h.state())) << h.state().status.text;
  EXPECT_TRUE(h.app().teacher().device().lent()) << "the session has the app's device";
  const std::string id = h.state().trainee.run.session_id;
  EXPECT_EQ(id, "0001-pull-left-right-forward-training-eyes-closed");

  // the device takes the grip to the start and counts down, then guides: the view stays blank
  ASSERT_TRUE(RunUntil(h, [](const AppState& s) { return s.trainee.run.live == LiveStage::kCountdown; }, 20.0));
  ASSERT_TRUE(RunUntil(h, [](const AppState& s) { return s.trainee.run.live == LiveStage::kGuiding; }, 10.0));
  h.driver().Frames(30);
  {
    SCOPED_TRACE("blanked while the hand is guided");
    const AppState& s = h.state();
    EXPECT_TRUE(EyesClosedBlanking(s.trainee));
    EXPECT_EQ(StateValue(s, "trainee.blanked"), "true");
    EXPECT_GT(s.trainee.run.live_path_D_m.size(), 10u) << "the grip's path is recorded";
    const SceneDescription scene = TraineeScene(s);
    EXPECT_TRUE(scene.polylines.empty());
    EXPECT_TRUE(scene.tubes.empty());
    EXPECT_TRUE(scene.spheres.empty());
    EXPECT_TRUE(scene.boxes.empty());
    EXPECT_FALSE(h.driver().Exists("trainee.scene")) << "no 3-D view behind the notice";
    EXPECT_TRUE(h.driver().Item("trainee.blank").visible);
    EXPECT_TRUE(h.driver().Exists("trainee.blank.title"));
    EXPECT_TRUE(h.driver().Exists("trainee.cue"));
    EXPECT_GE(s.trainee.run.cues, 1);
    EXPECT_TRUE(s.trainee.run.cue_go) << "the start cue";
  }
  ASSERT_TRUE(RunUntil(h, [](const AppState& s) { return !Running(s); }, 60.0));
  const AppState& s = h.state();
  ASSERT_EQ(s.trainee.run.stage, RunStage::kDone) << s.trainee.run.message;
  EXPECT_FALSE(h.app().teacher().device().lent()) << "the device is back with the app";
  EXPECT_FALSE(EyesClosedBlanking(s.trainee));
  EXPECT_GE(s.trainee.run.cues, 4) << "a start and a stop cue per trial";

  // two trials stored, each scored against the model and the expert's expected likelihood
  ASSERT_EQ(s.trainee.run.results.size(), 2u);
  core::TraineeStore store(root_.string());
  const core::SessionRecord stored = store.LoadSession("ann", id);
  EXPECT_TRUE(stored.complete);
  ASSERT_EQ(stored.trials.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const TrialResult& r = s.trainee.run.results[i];
    EXPECT_EQ(r.record.index, i);
    EXPECT_TRUE(std::isfinite(r.record.score.loglik_mean));
    EXPECT_EQ(r.record.score.loglik_mean, stored.trials[i].score.loglik_mean);
    ASSERT_TRUE(r.record.expected_loglik_mean);
    // guided by the device, the attempt scores near the expert's own demos
    EXPECT_GT(r.record.score.loglik_mean, *r.record.expected_loglik_mean - 5.0);
    EXPECT_GT(r.record.score.rmse, 0.0);
    EXPECT_LT(r.record.score.rmse, 0.01) << "within a centimetre of the GMR mean";
    EXPECT_GT(r.trajectory.samples(), 50);
    EXPECT_TRUE(h.driver().Exists("trainee.score." + std::to_string(i + 1)));
  }
  // the history chart gained the points, and the overlay shows once the session has ended
  EXPECT_EQ(s.trainee.history.history.rows.size(), 2u);
  EXPECT_TRUE(h.driver().Item("trainee.history.training.series.eyes-closed").visible);
  EXPECT_FALSE(h.driver().Exists("trainee.history.training.series.eyes-open"));
  const SceneDescription after = TraineeScene(s);
  ASSERT_EQ(after.polylines.size(), 1u) << "the last attempt on the target";
  EXPECT_EQ(after.polylines[0].points_D_m.size(), static_cast<std::size_t>(s.trainee.run.results[1].trajectory.samples()));
  EXPECT_EQ(after.tubes.size(), 1u);
  EXPECT_TRUE(h.driver().Exists("trainee.scene"));
  // choosing trial 1 overlays it instead
  h.driver().Click("trainee.score.1");
  EXPECT_EQ(h.app().ui().trainee.shown_trial, 0);
}

TEST_F(TraineeTest, CancelDropsTheTrialLeavesForcesAtZeroAndResumeFinishesTheSession) {
  NullHost h(Initial("sim:novice:average", 1));
  CreateTrainee(h, "ann");
  h.driver().Click("trainee.start");
  ASSERT_TRUE(RunUntil(h, [](const AppState& s) { return s.trainee.run.live == LiveStage::kGuiding; }, 30.0));
  h.driver().Frames(20);
  {
    SCOPED_TRACE("eyes open: target, live grip and its path in the view");
    const SceneDescription scene = TraineeScene(h.state());
    EXPECT_EQ(scene.tubes.size(), 1u);
    EXPECT_EQ(scene.spheres.size(), 1u);
    ASSERT_EQ(scene.polylines.size(), 1u);
    EXPECT_GT(scene.polylines[0].points_D_m.size(), 5u);
    EXPECT_TRUE(h.driver().Exists("trainee.scene"));
    EXPECT_FALSE(h.driver().Exists("trainee.blank"));
  }
  h.driver().Click("trainee.cancel");
  ASSERT_TRUE(RunUntil(h, [](const AppState& s) { return !Running(s); }, 5.0));
  const AppState& s = h.state();
  EXPECT_EQ(s.trainee.run.stage, RunStage::kCancelled);
  EXPECT_TRUE(s.trainee.run.results.empty()) << "the trial in progress is not stored";
  EXPECT_EQ(s.trainee.resumable, s.trainee.run.session_id);
  h.driver().Frames(3);
  const dev::ServoSnapshot& snap = h.app().teacher().device().latest();
  EXPECT_EQ(snap.guidance.phase, core::GuidancePhase::kIdle);
  EXPECT_EQ(snap.f_cmd_D_N.norm(), 0.0) << "no force after the cancel";
  EXPECT_TRUE(s.device.forces_armed);

  ASSERT_FALSE(h.driver().Item("trainee.resume").disabled);
  h.driver().Click("trainee.resume");
  ASSERT_TRUE(Running(h.state()));
  ASSERT_TRUE(RunUntil(h, [](const AppState& s) { return !Running(s); }, 60.0));
  EXPECT_EQ(h.state().trainee.run.stage, RunStage::kDone) << h.state().trainee.run.message;
  ASSERT_EQ(h.state().trainee.run.results.size(), 1u);
  // the device kept moving across the hand-overs between the app's loop and the session's
  EXPECT_LT(h.state().trainee.run.results[0].record.score.rmse, 0.01) << "guided within a centimetre";
  EXPECT_TRUE(h.state().trainee.resumable.empty());
  EXPECT_TRUE(core::TraineeStore(root_.string()).LoadSession("ann", h.state().trainee.run.session_id).complete);
}

// the interactive window's clocks: the servo loops on their own threads at 1 kHz, the session on
// its worker; the UI thread keeps drawing frames and sees every stage of the trial as it happens.
// On a loaded machine without real-time scheduling the loop may miss a deadline: then the safety
// fault must end the session with a clear message and give the device back, which is checked too.
TEST_F(TraineeTest, InRealTimeTheUiKeepsDrawingWhileTheSessionRunsAndCancelStopsIt) {
  AppState initial = Initial("sim:novice:average", 1);
  initial.realtime_devices = true;
  initial.trainee.settings.countdown_s = 1;
  NullHost h(initial);
  ASSERT_TRUE(h.state().device.realtime);
  CreateTrainee(h, "ann");
  h.driver().Click("trainee.start");
  ASSERT_TRUE(Running(h.state())) << h.state().status.text;
  std::set<LiveStage> seen;
  const long frame0 = h.state().frame;
  for (int i = 0; i < 3000 && Running(h.state()) && h.state().trainee.run.live != LiveStage::kGuiding; ++i) {
    h.driver().Frames(1);
    seen.insert(h.state().trainee.run.live);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(seen.count(LiveStage::kMovingToStart)) << "the UI drew frames while the device moved to the start";
  EXPECT_GT(h.state().frame - frame0, 20);
  const SessionRunView& run = h.state().trainee.run;
  if (Running(h.state())) {
    ASSERT_EQ(run.live, LiveStage::kGuiding) << "guidance did not start within 15 s";
    EXPECT_TRUE(seen.count(LiveStage::kCountdown));
    h.driver().Click("trainee.cancel");
    for (int i = 0; i < 400 && Running(h.state()); ++i) {
      h.driver().Frames(1);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_EQ(run.stage, RunStage::kCancelled) << run.message;
  } else {
    // the loaded-machine path: a missed deadline tripped the safety filter
    EXPECT_EQ(run.stage, RunStage::kFailed);
    EXPECT_NE(run.message.find("faulted"), std::string::npos) << run.message;
    EXPECT_EQ(h.state().status.severity, Severity::kError);
  }
  EXPECT_FALSE(Running(h.state()));
  EXPECT_FALSE(h.app().teacher().device().lent());
  EXPECT_TRUE(run.results.empty());
  h.driver().Frames(3);
  EXPECT_EQ(h.app().teacher().device().latest().guidance.phase, core::GuidancePhase::kIdle);
  EXPECT_TRUE(h.state().device.connected);
}

TEST_F(TraineeTest, TheForceOffEndsASessionAndLatchesTheForcesOff) {
  NullHost h(Initial("sim:novice:average", 3));
  CreateTrainee(h, "ann");
  h.driver().Click("trainee.start");
  ASSERT_TRUE(RunUntil(h, [](const AppState& s) { return s.trainee.run.live == LiveStage::kGuiding; }, 30.0));
  h.driver().Press({Key::kEscape});
  ASSERT_TRUE(RunUntil(h, [](const AppState& s) { return !Running(s); }, 2.0));
  h.driver().Frames(2);
  EXPECT_EQ(h.state().trainee.run.stage, RunStage::kCancelled);
  EXPECT_FALSE(h.state().forces_enabled);
  const dev::ServoSnapshot& snap = h.app().teacher().device().latest();
  EXPECT_EQ(snap.f_cmd_D_N.norm(), 0.0);
  EXPECT_FALSE(h.state().device.forces_armed);
  // no new session while the forces are off
  h.driver().Click("trainee.start");
  EXPECT_FALSE(Running(h.state()));
  EXPECT_NE(h.state().status.text.find("Forces are off"), std::string::npos) << h.state().status.text;
}

TEST_F(TraineeTest, ACorruptSessionFileIsReportedAndSkippedInTheHistory) {
  {
    core::TraineeStore store(root_.string());
    store.CreateTrainee("ann");
    const core::LocatedSkill skill = core::LocateSkill(root_.string(), kSkill, std::string(HST_ASSETS_DIR) + "/skills");
    core::SessionPlan plan;
    plan.skill = kSkill;
    plan.trials = 2;
    const core::SessionRecord session = store.CreateSession("ann", plan, skill.model);
    core::Demonstration trajectory;
    trajectory.input = Eigen::VectorXd::LinSpaced(60, 0.0, 3.0);
    trajectory.values = Eigen::MatrixXd::Zero(60, 3);
    trajectory.values.col(0) = Eigen::VectorXd::LinSpaced(60, 0.0, 0.03);
    core::TrialRecord record;
    record.score.loglik_mean = -4.5;
    record.expected_loglik_mean = skill.model.expected_loglik_mean;
    store.AppendTrial("ann", session.id, record, trajectory);
    const core::SessionRecord broken = store.CreateSession("ann", plan, skill.model);
    std::ofstream(fs::path(store.SessionDir("ann", broken.id)) / "session.json") << "{\"plan\": [1, 2";
  }
  AppState initial = Initial("");
  initial.trainee.trainee = "ann";
  NullHost h(initial);
  const TraineeState& t = h.state().trainee;
  EXPECT_EQ(t.trainee, "ann");
  ASSERT_EQ(t.history.history.rows.size(), 1u) << "the readable session's trial";
  EXPECT_EQ(t.history.history.rows[0].trial.score.loglik_mean, -4.5);
  ASSERT_EQ(t.history.history.problems.size(), 1u);
  EXPECT_NE(t.history.history.problems[0].find("session.json"), std::string::npos) << t.history.history.problems[0];
  EXPECT_TRUE(h.driver().Item("trainee.history_problems").visible);
  EXPECT_TRUE(h.driver().Exists("trainee.history.training.series.eyes-open"));
  EXPECT_TRUE(h.driver().Exists("trainee.history.training.series.expected"));
  // the export writes what the pane shows, atomically, into the trainee's folder
  h.driver().Click("trainee.export_csv");
  const fs::path csv = root_ / "trainees" / "ann" / ("history-" + std::string(kSkill) + ".csv");
  EXPECT_EQ(t.history.exported_csv, csv.string());
  std::ifstream in(csv);
  std::string header, row, extra;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header.rfind("trainee,session,skill,phase,condition,trial,loglik_mean", 0), 0u) << header;
  EXPECT_NE(row.find("-4.5"), std::string::npos) << row;
  EXPECT_FALSE(std::getline(in, extra) && !extra.empty()) << "one trial, one row";
  // the charts as PNG need a GL context; without one (this host) the export says so and goes on
  h.driver().Click("trainee.export_png");
  EXPECT_EQ(h.state().status.severity, Severity::kError);
  EXPECT_NE(h.state().status.text.find("PNG export"), std::string::npos) << h.state().status.text;
  EXPECT_TRUE(t.history.exported_png.empty());
}

}  // namespace
}  // namespace hst::ui
