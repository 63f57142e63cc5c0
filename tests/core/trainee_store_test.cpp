// Trainee profiles and session files: round trips, a crash mid-trial, corrupt and hostile files,
// resuming, and the history's eyes-open vs eyes-closed comparison.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/csv_io.h"
#include "core/error.h"
#include "core/skill_lookup.h"
#include "core/skill_lookup.h"
#include "core/trainee_history.h"
#include "core/trainee_store.h"

namespace hst::core {
namespace {

namespace fs = std::filesystem;

class TraineeStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("hst_trainee_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static const SkillModel& Model() {
    static const SkillModel model = [] {
      CsvReadOptions csv;
      csv.input_column = "t";
      csv.channels = {"x", "y", "z"};
      const DemoSet demos = ReadDemoSet(std::string(HST_ASSETS_DIR) + "/skills/pull-left-right-forward/demos.csv", csv);
      return TrainSkill(demos, PaperSkillTraining()).model;
    }();
    return model;
  }

  static Demonstration Line(int samples, double offset_m) {
    Demonstration d;
    d.input = Eigen::VectorXd::LinSpaced(samples, 0.0, 4.0);
    d.values.resize(samples, 3);
    for (int i = 0; i < samples; ++i) d.values.row(i) << 0.01 * i / samples + offset_m, -0.02, 0.001 * i;
    return d;
  }

  static TrialRecord Trial(int index, double loglik_mean) {
    TrialRecord t;
    t.index = index;
    t.finished_utc = "2026-12-13T23:00:00Z";
    t.gain = 0.5;
    t.score.loglik_mean = loglik_mean;
    t.score.loglik = 40 * loglik_mean;
    t.score.n = 40;
    t.score.rmse = 0.0012345678901234;
    t.score.dtw = 0.001;
    t.score.duration = 4.0;
    t.score.duration_error = -0.25;
    t.expected_loglik_mean = 7.5;
    t.guidance_error_m = 0.0004;
    return t;
  }

  SessionPlan Plan(SessionCondition c = SessionCondition::kEyesOpen, SessionPhase p = SessionPhase::kTraining) const {
    SessionPlan plan;
    plan.skill = "pull-left-right-forward";
    plan.condition = c;
    plan.phase = p;
    plan.trials = 3;
    plan.device = "sim:novice:average";
    plan.schedule.kind = ScheduleKind::kFading;
    plan.schedule.fading = {1.0, 0.25, 3};
    return plan;
  }

  static void Write(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }

  fs::path root_;
};

TEST_F(TraineeStoreTest, ProfilesAndSessionsRoundTrip) {
  TraineeStore store(root_.string());
  EXPECT_TRUE(store.TraineeNames().empty());
  store.CreateTrainee("alice", "right-handed");
  store.CreateTrainee("bob");
  EXPECT_EQ(store.TraineeNames(), (std::vector<std::string>{"alice", "bob"}));
  EXPECT_EQ(store.LoadTrainee("alice").notes, "right-handed");
  EXPECT_THROW(store.CreateTrainee("alice"), InputError);

  SessionRecord s = store.CreateSession("alice", Plan(), Model());
  EXPECT_EQ(s.id, "0001-pull-left-right-forward-training-eyes-open");
  const TrialRecord stored = store.AppendTrial("alice", s.id, Trial(0, 3.25), Line(50, 0.0));
  EXPECT_EQ(stored.samples, 50);
  EXPECT_EQ(stored.samples_file, "trial_001.csv");
  store.AppendTrial("alice", s.id, Trial(1, 4.5), Line(60, 0.001));

  const SessionRecord back = store.LoadSession("alice", s.id);
  EXPECT_TRUE(back.problems.empty());
  EXPECT_EQ(back.plan.skill, "pull-left-right-forward");
  EXPECT_EQ(back.plan.schedule.kind, ScheduleKind::kFading);
  EXPECT_EQ(back.plan.schedule.fading.last_gain, 0.25);
  ASSERT_EQ(back.trials.size(), 2u);
  EXPECT_EQ(back.trials[1].score.loglik_mean, 4.5);
  EXPECT_EQ(back.trials[0].score.rmse, 0.0012345678901234);  // exact: shortest round-trip text
  EXPECT_EQ(*back.trials[0].score.duration_error, -0.25);
  EXPECT_EQ(back.next_trial(), 2);
  EXPECT_TRUE(back.resumable());

  const Demonstration d = store.LoadTrialTrajectory("alice", s.id, back.trials[1]);
  EXPECT_EQ(d.samples(), 60);
  EXPECT_EQ(d.values(59, 0), Line(60, 0.001).values(59, 0));
  // the stored model is the one scored against, bit for bit
  const SkillModel m = store.LoadSessionModel("alice", s.id);
  EXPECT_EQ(m.gmm.means, Model().gmm.means);

  store.FinishSession("alice", s.id);
  EXPECT_TRUE(store.LoadSession("alice", s.id).complete);
  EXPECT_EQ(store.CreateSession("alice", Plan(), Model()).id.substr(0, 5), "0002-");
}

TEST_F(TraineeStoreTest, ACrashMidTrialLosesOnlyThatTrialAndTheSessionResumes) {
  TraineeStore store(root_.string());
  const SessionRecord s = store.CreateSession("carol", Plan(), Model());
  store.AppendTrial("carol", s.id, Trial(0, 2.0), Line(40, 0.0));
  // the trial in progress when the process died: its trajectory reached the disk, its record did
  // not, and an atomic writer's temporary file was left behind
  const fs::path dir = store.SessionDir("carol", s.id);
  fs::copy_file(dir / "trial_001.csv", dir / "trial_002.csv");
  Write(dir / ".trial_002.json.tmp123", "{\"schema_version\": 1, \"ki");

  const SessionRecord back = store.LoadSession("carol", s.id);
  EXPECT_TRUE(back.problems.empty());
  ASSERT_EQ(back.trials.size(), 1u);
  EXPECT_EQ(back.next_trial(), 1);
  EXPECT_EQ(store.FindResumable("carol", Plan()), s.id);
  // another condition does not resume it
  EXPECT_EQ(store.FindResumable("carol", Plan(SessionCondition::kEyesClosed)), "");
  // the resumed trial overwrites the orphan trajectory
  store.AppendTrial("carol", s.id, Trial(1, 2.5), Line(45, 0.0));
  EXPECT_EQ(store.LoadSession("carol", s.id).trials.size(), 2u);
  EXPECT_EQ(store.LoadTrialTrajectory("carol", s.id, store.LoadSession("carol", s.id).trials[1]).samples(), 45);
}

TEST_F(TraineeStoreTest, CorruptFilesAreReportedWithTheFileAndSkipped) {
  TraineeStore store(root_.string());
  const SessionRecord a = store.CreateSession("dave", Plan(), Model());
  store.AppendTrial("dave", a.id, Trial(0, 1.0), Line(40, 0.0));
  store.AppendTrial("dave", a.id, Trial(1, 1.5), Line(40, 0.0));
  const SessionRecord b = store.CreateSession("dave", Plan(SessionCondition::kEyesClosed), Model());
  const fs::path adir = store.SessionDir("dave", a.id), bdir = store.SessionDir("dave", b.id);

  // a trial record with a syntax error on line 3, and one that points outside the session
  Write(adir / "trial_002.json", "{\n \"schema_version\": 1,\n \"kind\": trainee-trial\n}\n");
  std::string hostile = TrialRecordToJson(Trial(2, 9.0));
  hostile.replace(hostile.find("\"samples_file\": \"\""), 18, "\"samples_file\": \"../../../../etc/passwd\"");
  Write(adir / "trial_003.json", hostile);
  const SessionRecord back = store.LoadSession("dave", a.id);
  ASSERT_EQ(back.trials.size(), 1u);
  ASSERT_EQ(back.problems.size(), 2u);
  EXPECT_NE(back.problems[0].find((adir / "trial_002.json").string() + ":3:"), std::string::npos) << back.problems[0];
  EXPECT_NE(back.problems[1].find("samples_file"), std::string::npos) << back.problems[1];

  // a session file that is binary junk: the listing skips that session and names the file
  Write(bdir / "session.json", std::string("\x7f" "ELF\0\0\x01", 7));
  std::vector<std::string> problems;
  const auto list = store.ListSessions("dave", &problems);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].id, a.id);
  bool named = false;
  for (const auto& p : problems) named = named || p.find((bdir / "session.json").string()) != std::string::npos;
  EXPECT_TRUE(named);
  EXPECT_THROW(store.LoadSession("dave", b.id), InputError);

  // a plan with an unknown condition names the JSON path
  Write(bdir / "session.json",
        "{\"schema_version\": 1, \"kind\": \"trainee-session\", \"id\": \"" + b.id +
            "\", \"complete\": false, \"plan\": {\"skill\": \"s\", \"condition\": \"blindfolded\", \"phase\": \"training\", "
            "\"trials\": 2}}");
  try {
    store.LoadSession("dave", b.id);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plan.condition"), std::string::npos) << e.what();
  }
}

TEST_F(TraineeStoreTest, HostileNamesAreRefused) {
  TraineeStore store(root_.string());
  for (const std::string& bad : std::vector<std::string>{"", "../hst-escape-probe", "a/b", ".hidden", "-rf", std::string(65, 'a'), "x\ny"})
    EXPECT_THROW(store.CreateTrainee(bad), InputError) << bad;
  SessionPlan plan = Plan();
  plan.skill = "../../etc";
  EXPECT_THROW(store.CreateSession("erin", plan, Model()), InputError);
  EXPECT_THROW(LocateSkill(root_.string(), "../skills"), InputError);
  EXPECT_FALSE(fs::exists(root_.parent_path() / "hst-escape-probe"));
}

TEST_F(TraineeStoreTest, HistoryComparesTheConditionsAsThePaperDoes) {
  TraineeStore store(root_.string());
  const SessionRecord open = store.CreateSession("fay", Plan(SessionCondition::kEyesOpen), Model());
  const SessionRecord closed = store.CreateSession("fay", Plan(SessionCondition::kEyesClosed), Model());
  store.AppendTrial("fay", open.id, Trial(0, -4.0), Line(40, 0));
  store.AppendTrial("fay", open.id, Trial(1, -2.0), Line(40, 0));
  store.AppendTrial("fay", closed.id, Trial(0, -7.0), Line(40, 0));
  const TraineeHistory h = LoadTraineeHistory(store, "fay");
  ASSERT_EQ(h.rows.size(), 3u);
  const auto c = CompareConditions(h);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_DOUBLE_EQ(c[0].eyes_open_mean, -3.0);
  EXPECT_DOUBLE_EQ(c[0].eyes_closed_mean, -7.0);
  EXPECT_DOUBLE_EQ(c[0].relative_difference, 4.0 / 7.0);  // eyes-open 57 % better
  EXPECT_DOUBLE_EQ(RelativeDifference(6.0, 4.0), 0.5);     // positive scores too
  const std::string csv = HistoryCsv(h);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_NE(csv.find("fay,0001-pull-left-right-forward-training-eyes-open,pull-left-right-forward,training,eyes-open,2,-2,"),
            std::string::npos)
      << csv;
}

TEST_F(TraineeStoreTest, ATrainedSkillKnowsItsTargets) {
  const SkillModel& m = Model();
  EXPECT_EQ(m.D(), 4);
  EXPECT_GE(m.K(), 3);
  EXPECT_LE(m.K(), 12);
  ASSERT_TRUE(m.expected_loglik_mean && m.expected_duration && m.input_range);
  EXPECT_GT(*m.expected_duration, 4.0);  // the demos take 4.2-5.3 s
  EXPECT_LT(*m.expected_duration, 5.5);
  EXPECT_EQ(m.input_range->min, 1.0);   // time as the step index 1..40
  EXPECT_EQ(m.input_range->max, 40.0);
  // the teacher's mean score is the training data's own level (the same points, preprocessed alike)
  EXPECT_NEAR(*m.expected_loglik_mean, m.training->loglik_mean, 1e-9);
  // a skill that exists only as demos is fitted when it is looked up; a missing one lists the rest
  const LocatedSkill s = LocateSkill(root_.string(), "pull-left-right-forward", std::string(HST_ASSETS_DIR) + "/skills");
  EXPECT_EQ(s.model.K(), m.K());
  EXPECT_NE(s.note.find("bundled"), std::string::npos);
  try {
    LocateSkill(root_.string(), "juggling", std::string(HST_ASSETS_DIR) + "/skills");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lift-push-lower-return"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hst::core
