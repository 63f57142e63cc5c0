// What a crash leaves in the few places the random kills rarely hit, made on purpose: a session
// folder being created, a session whose last trial was stored but not yet marked complete, and
// an interrupted recording next to new ones. Each must load without problems and never be
// overwritten.
#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/model_io.h"
#include "core/skill_lookup.h"
#include "core/trainee_history.h"
#include "core/trainee_store.h"
#include "core/workspace.h"
#include "tests/crash/crash_test_support.h"

namespace hst::crash_test {
namespace {

namespace fs = std::filesystem;

pid_t DeadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) std::_Exit(0);
  Wait(pid);
  return pid;
}

core::SessionPlan Plan(int trials) {
  core::SessionPlan plan;
  plan.skill = "pull-left-right-forward";
  plan.trials = trials;
  plan.device = "sim:novice:average";
  return plan;
}

const core::SkillModel& Model() {
  static const core::SkillModel model =
      core::LocateSkill("/nonexistent", "pull-left-right-forward", std::string(HST_ASSETS_DIR) + "/skills").model;
  return model;
}

core::Demonstration Trajectory() {
  core::Demonstration d{Eigen::VectorXd::LinSpaced(50, 0.0, 0.49), Eigen::MatrixXd::Zero(50, 3)};
  d.values.col(0) = Eigen::VectorXd::LinSpaced(50, -0.02, 0.02);
  return d;
}

TEST(InterruptedWrites, ASessionFolderBeingCreatedIsNoSessionAndIsCleanedUp) {
  Scratch dir("interrupted_session");
  core::TraineeStore store(dir.path().string());
  store.CreateTrainee("ann");
  // what a process killed inside CreateSession leaves: its hidden staging folder, half filled
  const fs::path sessions = fs::path(store.TraineeDir("ann")) / "sessions";
  const fs::path staging = sessions / (".0001-pull-left-right-forward-training-eyes-open." + std::to_string(DeadPid()) + ".tmp");
  fs::create_directories(staging);
  core::SaveSkillModel((staging / "model.json").string(), Model());
  std::vector<std::string> problems;
  EXPECT_TRUE(store.ListSessions("ann", &problems).empty());
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_TRUE(core::LoadTraineeHistory(store, "ann").problems.empty());
  EXPECT_TRUE(store.TraineeNames(&problems) == std::vector<std::string>{"ann"});
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_TRUE(store.FindResumable("ann", Plan(3)).empty());
  // the next session takes number 1 and the dead process's folder is gone
  const core::SessionRecord s = store.CreateSession("ann", Plan(3), Model());
  EXPECT_EQ(s.id.rfind("0001-", 0), 0u) << s.id;
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(FilesWhere(sessions, [](const std::string& n) { return n[0] == '.'; }).size(), 0u);
  EXPECT_TRUE(fs::exists(fs::path(store.SessionDir("ann", s.id)) / "session.json"));
}

TEST(InterruptedWrites, ATrainerKilledBeforeMarkingItsLastTrialLeavesACompleteSession) {
  Scratch dir("interrupted_finish");
  core::TraineeStore store(dir.path().string());
  const core::SessionRecord s = store.CreateSession("bo", Plan(2), Model());
  for (int i = 0; i < 2; ++i) {
    core::TrialRecord t;
    t.index = i;
    store.AppendTrial("bo", s.id, t, Trajectory());
  }
  // no FinishSession: killed right after the last trial was stored
  const core::SessionRecord loaded = store.LoadSession("bo", s.id);
  EXPECT_TRUE(loaded.complete);
  EXPECT_FALSE(loaded.resumable());
  const std::vector<core::SessionSummary> list = store.ListSessions("bo");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_TRUE(list[0].complete);
  EXPECT_TRUE(store.FindResumable("bo", Plan(2)).empty()) << "a full session is not resumed";
}

TEST(InterruptedWrites, AnInterruptedRecordingIsListedKeptAndNeverOverwritten) {
  Scratch dir("interrupted_recording");
  const core::Workspace ws(dir.path().string());
  ws.CreateSkill("wave");
  const std::string demos = ws.DemosDir("wave");
  core::WriteFileAtomic(demos + "/demo_01.csv", "t,x,y,z\n0,0,0,0\n0.001,0.001,0,0\n");
  // a recording cut off by a crash: whole rows up to the last flush
  const std::string partial = "t,x,y,z,vx,vy,vz,fx,fy,fz,buttons\n0,0,0,0,0,0,0,0,0,0,4\n0.001,0.0001,0,0,0,0,0,0,0,0,4\n";
  core::WriteFileAtomic(demos + "/demo_02.csv.partial", partial);
  // and one killed before any row reached the disk
  core::WriteFileAtomic(demos + "/demo_03.csv.partial", "t,x,y,z,vx,vy,vz,fx,fy,fz,buttons\n");
  const core::SkillContents skill = ws.LoadSkill("wave");
  EXPECT_TRUE(skill.problems.empty()) << skill.problems.front();
  ASSERT_EQ(skill.files.size(), 1u);
  ASSERT_EQ(skill.interrupted.size(), 2u);
  EXPECT_EQ(skill.interrupted[0].name, "demo_02");
  EXPECT_EQ(skill.interrupted[0].samples, 2);
  EXPECT_EQ(skill.interrupted[1].samples, 0);
  // the next recording does not reuse (and truncate) an interrupted one's number
  EXPECT_EQ(fs::path(ws.NextDemoPath("wave")).filename(), "demo_04.csv");
  // keeping it makes it a demo; an empty one cannot be kept
  ws.KeepInterruptedRecording("wave", "demo_02");
  EXPECT_EQ(ws.LoadSkill("wave").files.size(), 2u);
  EXPECT_FALSE(fs::exists(demos + "/demo_02.csv.partial"));
  EXPECT_THROW(ws.KeepInterruptedRecording("wave", "demo_03"), core::InputError);
  EXPECT_TRUE(fs::exists(demos + "/demo_03.csv.partial"));
  EXPECT_THROW(ws.KeepInterruptedRecording("wave", "demo_01"), core::InputError);
}

}  // namespace
}  // namespace hst::crash_test
