// Teacher mode through its real panels, with no renderer: the scripted expert records on the
// simulated Falcon when "Record" is clicked, demos appear and can be discarded and restored, the
// fit runs off the UI thread and finds the skill's K, the model saves and reloads exactly, and
// hostile names, corrupt files and the emergency force-off behave.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/model_io.h"
#include "tests/ui/null_host.h"
#include "ui/teacher_controller.h"

namespace hst::ui {
namespace {

namespace fs = std::filesystem;
using test::NullHost;

constexpr const char* kSkill = "pull-left-right-forward";

class TeacherTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / ("hst_teacher_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  AppState Initial(const std::string& device) const {
    AppState s;
    s.screen = Screen::kTeacher;
    s.workspace_dir = root_.string();
    s.assets_dir = HST_ASSETS_DIR;
    s.start_device = device;
    s.teacher.skill.name = kSkill;
    return s;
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
  fs::path root_;
};

TEST_F(TeacherTest, FirstStartShowsTheBundledSkillAndTheConnectedDevice) {
  NullHost h(Initial("sim:mouse"));
  const AppState& s = h.state();
  EXPECT_EQ(s.teacher.skills.size(), 2u);
  EXPECT_EQ(s.teacher.skill.name, kSkill);
  EXPECT_GE(s.teacher.skill.demos.demo_count(), 3);
  EXPECT_TRUE(s.device.connected);
  EXPECT_EQ(s.device.health, "ok");
  EXPECT_TRUE(s.device.mouse_hand);
  // virtual time: one batch of 1 ms ticks per frame, so the loop's clock follows the UI's
  EXPECT_NEAR(h.app().teacher().device().latest().t_s, s.time_s, 0.002);
  for (const char* name : {"teacher.record", "teacher.fit", "teacher.scene", "teacher.xyz", "teacher.bic",
                           "teacher.grip_pad", "teacher.demo.demo_01", "device.status_line"})
    EXPECT_TRUE(h.driver().Exists(name)) << name;
  EXPECT_TRUE(h.driver().Item("teacher.save_model").disabled) << "no model yet: nothing to save";
}

TEST_F(TeacherTest, TheScriptedExpertRecordsADemoWhenRecordIsClicked) {
  NullHost h(Initial("sim:expert:pull-left-right-forward"));
  if (h.state().device.error.find("not in this build") != std::string::npos)
    GTEST_SKIP() << "the device factory has no scripted expert yet: " << h.state().device.error;
  ASSERT_TRUE(h.state().device.connected) << h.state().device.error;
  const int before = h.state().teacher.skill.demos.demo_count();
  h.driver().Click("teacher.record");
  EXPECT_EQ(h.state().teacher.expert_demos_pending, 1);
  // the expert moves to the start, presses the centre button and performs: the recorder streams it
  ASSERT_TRUE(RunUntil(h, [](const AppState& s) { return s.device.recording; }, 10.0));
  ASSERT_TRUE(RunUntil(h, [](const AppState& s) { return s.device.live_path_D_m.size() > 100; }, 5.0));
  EXPECT_TRUE(h.driver().Exists("teacher.xyz.series.recording")) << "the demo shows while it is recorded";
  ASSERT_TRUE(RunUntil(h, [&](const AppState& s) { return s.teacher.skill.demos.demo_count() == before + 1; }, 20.0));
  const AppState& s = h.state();
  EXPECT_EQ(s.teacher.expert_demos_pending, 0);
  EXPECT_FALSE(s.device.recording);
  // the new demo is selected at once, a 1 kHz recording of a few seconds in the workspace
  ASSERT_EQ(s.teacher.selected_demo, before);
  const core::DemoFile& f = s.teacher.skill.files.back();
  EXPECT_EQ(fs::path(f.path).parent_path(), root_ / "skills" / kSkill / "demos");
  EXPECT_GT(f.duration_s, 2.0);
  EXPECT_NEAR(f.samples, f.duration_s * 1000.0, 2.0);
  // it moved: the gesture spans centimetres
  const Eigen::MatrixXd& v = s.teacher.skill.demos.demos.back().values;
  EXPECT_GT((v.colwise().maxCoeff() - v.colwise().minCoeff()).maxCoeff(), 0.02);
}

TEST_F(TeacherTest, DiscardMovesADemoToTheTrashAndUndoBringsItBack) {
  NullHost h(Initial(""));
  const int n = h.state().teacher.skill.demos.demo_count();
  h.driver().Click("teacher.demo.demo_02");
  EXPECT_EQ(h.state().teacher.selected_demo, 1);
  h.driver().Click("teacher.discard");
  EXPECT_EQ(h.state().teacher.skill.demos.demo_count(), n - 1);
  EXPECT_TRUE(fs::exists(root_ / "skills" / kSkill / "trash" / "demo_02.csv"));
  EXPECT_FALSE(h.driver().Exists("teacher.demo.demo_02"));
  h.driver().Click("teacher.undo_discard");
  EXPECT_EQ(h.state().teacher.skill.demos.demo_count(), n);
  EXPECT_TRUE(h.driver().Exists("teacher.demo.demo_02"));
  EXPECT_TRUE(h.driver().Item("teacher.undo_discard").disabled);
}

TEST_F(TeacherTest, FitRunsOffTheUiThreadAndFindsTheDirectionChangeK) {
  NullHost h(Initial(""));
  h.driver().Click("teacher.fit.strategy");
  h.driver().Click("teacher.fit.strategy.direction");
  EXPECT_EQ(h.state().teacher.fit_settings.strategy, KStrategy::kDirection);
  h.driver().Click("teacher.fit");
  EXPECT_EQ(h.state().teacher.fit.stage, FitStage::kRunning);
  // frames keep coming while the worker fits
  const long frame = h.state().frame;
  ASSERT_TRUE(RunUntil(h, [](const AppState& s) { return s.teacher.fit.stage != FitStage::kRunning; }, 300.0));
  ASSERT_EQ(h.state().teacher.fit.stage, FitStage::kDone) << h.state().teacher.fit.message;
  EXPECT_GT(h.state().frame, frame);
  const core::SkillModel& m = *h.state().teacher.skill.model;
  // three strokes: pull left, right, forward
  EXPECT_EQ(m.K(), 3);
  ASSERT_TRUE(m.selection);
  EXPECT_FALSE(m.selection->table.empty()) << "the BIC sweep is run for the plot";
  EXPECT_FALSE(h.state().teacher.reproduction.empty());
  EXPECT_TRUE(h.driver().Exists("teacher.bic.series.BIC"));
  EXPECT_TRUE(h.driver().Exists("teacher.xyz.series.x"));

  // saved, and the file reloads exactly
  EXPECT_FALSE(h.driver().Item("teacher.save_model").disabled);
  h.driver().Press({Key::kS, true});
  EXPECT_TRUE(h.state().teacher.skill.model_on_disk);
  const core::SkillModel loaded = core::LoadSkillModel((root_ / "skills" / kSkill / "model.json").string());
  EXPECT_EQ(loaded.gmm.means, m.gmm.means);
  EXPECT_EQ(loaded.gmm.weights, m.gmm.weights);
  for (int k = 0; k < m.K(); ++k) EXPECT_EQ(loaded.gmm.covariances[k], m.gmm.covariances[k]);
}

TEST_F(TeacherTest, AHostileSkillNameIsRefusedWithAMessage) {
  NullHost h(Initial(""));
  h.driver().Click("teacher.new_skill");
  h.driver().Frames(2);  // the field takes the keyboard
  h.driver().Type("../../escape");
  h.driver().Press({Key::kEnter});
  EXPECT_NE(h.state().status.text.find("skill name"), std::string::npos) << h.state().status.text;
  EXPECT_EQ(h.state().status.severity, Severity::kError);
  EXPECT_FALSE(fs::exists(root_.parent_path() / "escape"));
  EXPECT_EQ(h.state().teacher.skills.size(), 2u);
  // a good one is created and selected
  h.driver().Click("teacher.new_skill");
  h.driver().Frames(2);
  h.driver().Type("circle");
  h.driver().Press({Key::kEnter});
  EXPECT_EQ(h.state().teacher.skill.name, "circle");
  EXPECT_TRUE(fs::is_directory(root_ / "skills" / "circle" / "demos"));
}

TEST_F(TeacherTest, ACorruptModelFileIsReportedAndTheDemosStillLoad) {
  fs::create_directories(root_ / "skills" / "broken" / "demos");
  std::ofstream(root_ / "skills" / "broken" / "model.json") << "{\"features\": [\"t\"";
  std::ofstream(root_ / "skills" / "broken" / "demos" / "demo_01.csv") << "t,x,y,z\n0,0,0,0\n0.5,0.01,0,0\n";
  AppState initial = Initial("");
  initial.teacher.skill.name = "broken";
  NullHost h(initial);
  EXPECT_EQ(h.state().teacher.skill.name, "broken");
  EXPECT_EQ(h.state().teacher.skill.demos.demo_count(), 1);
  EXPECT_FALSE(h.state().teacher.skill.model.has_value());
  ASSERT_EQ(h.state().teacher.skill.problems.size(), 1u);
  EXPECT_NE(h.state().status.text.find("model.json"), std::string::npos) << h.state().status.text;
  EXPECT_EQ(h.state().status.severity, Severity::kWarning);
}

TEST_F(TeacherTest, EscapeDropsTheForceAtOnceAndTheLoopLatchesIt) {
  NullHost h(Initial("sim:mouse"));
  h.driver().Press({Key::kEscape});
  h.driver().Frames(2);
  const dev::ServoSnapshot& snap = h.app().teacher().device().latest();
  EXPECT_EQ(snap.safety.fault, dev::ServoFault::kEmergencyStop);
  EXPECT_EQ(snap.f_cmd_D_N.norm(), 0.0);
  EXPECT_FALSE(h.state().device.forces_armed);
  EXPECT_NE(h.state().device.instructions.find("Forces are off"), std::string::npos);
  h.driver().Click("safety.enable_forces");
  h.driver().Frames(2);
  EXPECT_EQ(h.app().teacher().device().latest().safety.fault, dev::ServoFault::kNone);
}

TEST_F(TeacherTest, DraggingTheGripPadMovesTheSimulatedHandAndTheGripFollows) {
  NullHost h(Initial("sim:mouse"));
  const Eigen::Vector3d before = h.state().device.p_D_m;
  h.driver().Drag("teacher.grip_pad", ImVec2(30, -30));
  const Eigen::Vector3d target = h.state().device.hand_target_D_m;
  EXPECT_GT(target.y(), before.y() + 0.01) << "right on the pad is +y";
  EXPECT_GT(target.z(), before.z() + 0.01) << "up on the pad is +z";
  h.driver().Seconds(1.0);
  EXPECT_LT((h.state().device.p_D_m - target).norm(), 0.003);
  h.driver().Scroll("teacher.grip_pad", 2);
  EXPECT_NEAR(h.state().device.hand_target_D_m.x(), target.x() - 0.008, 1e-9) << "wheel up pushes away (-x)";
}

TEST_F(TeacherTest, RecordWithTheMouseHandCountsDownThenRecordsUntilStopped) {
  NullHost h(Initial("sim:mouse"));
  const int before = h.state().teacher.skill.demos.demo_count();
  h.driver().Press({Key::kR});
  EXPECT_EQ(StateValue(h.state(), "teacher.countdown"), "3");
  h.driver().Seconds(1.5);
  EXPECT_EQ(StateValue(h.state(), "teacher.countdown"), "2");
  EXPECT_FALSE(h.state().device.recording);
  h.driver().Seconds(2.0);
  EXPECT_TRUE(h.state().device.recording);
  h.driver().Drag("teacher.grip_pad", ImVec2(20, 10));
  h.driver().Seconds(1.0);
  h.driver().Press({Key::kR});
  h.driver().Frames(3);
  EXPECT_FALSE(h.state().device.recording);
  ASSERT_EQ(h.state().teacher.skill.demos.demo_count(), before + 1);
  EXPECT_NEAR(h.state().teacher.skill.files.back().duration_s, 1.5, 0.3);
}

}  // namespace
}  // namespace hst::ui
