// The workspace folder: first start, validated names, undo-safe deletes, corrupt files reported
// and skipped, read-only folders reported.
#include "core/workspace.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/csv_io.h"
#include "core/error.h"
#include "core/model_io.h"

namespace hst::core {
namespace {

namespace fs = std::filesystem;

class WorkspaceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("hst_workspace_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(root_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(root_, ec);
  }
  static void WriteText(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }
  fs::path root_;
};

TEST_F(WorkspaceTest, FirstStartCopiesTheBundledSkillsOnce) {
  Workspace ws(root_.string());
  const WorkspaceInit init = ws.Initialise(HST_ASSETS_DIR);
  EXPECT_TRUE(init.created);
  EXPECT_TRUE(init.problems.empty()) << init.problems.front();
  EXPECT_EQ(init.copied_skills, (std::vector<std::string>{"lift-push-lower-return", "pull-left-right-forward"}));
  EXPECT_TRUE(fs::is_directory(root_ / "trainees"));
  EXPECT_EQ(ws.SkillNames(), init.copied_skills);

  const SkillContents skill = ws.LoadSkill("pull-left-right-forward");
  EXPECT_TRUE(skill.problems.empty());
  // the bundled file's demos, one file each, same samples
  const DemoSet bundled = ReadDemoSet(std::string(HST_ASSETS_DIR) + "/skills/pull-left-right-forward/demos.csv");
  ASSERT_EQ(skill.demos.demo_count(), bundled.demo_count());
  ASSERT_GE(skill.demos.demo_count(), 3);
  EXPECT_EQ(skill.files.front().name, "demo_01");
  EXPECT_TRUE(skill.demos.demos[1].values.isApprox(bundled.demos[1].values.leftCols(3)));

  // the user deletes a skill: a later start does not bring it back
  fs::remove_all(root_ / "skills" / "lift-push-lower-return");
  const WorkspaceInit again = ws.Initialise(HST_ASSETS_DIR);
  EXPECT_FALSE(again.created);
  EXPECT_TRUE(again.copied_skills.empty());
  EXPECT_EQ(ws.SkillNames(), (std::vector<std::string>{"pull-left-right-forward"}));
}

TEST_F(WorkspaceTest, HostileNamesAreRejectedBeforeAnyPathIsBuilt) {
  Workspace ws(root_.string());
  for (const char* bad : {"", "..", ".", "../escape", "a/b", "/etc", "a\\b", " lead", "trail ", "dot.", "tab\there",
                          "new\nline", "\xc3\xa9t\xc3\xa9"}) {
    EXPECT_TRUE(NameProblem(bad).has_value()) << bad;
    EXPECT_THROW(ws.SkillDir(bad), InputError) << bad;
    EXPECT_THROW(ws.TraineeDir(bad), InputError) << bad;
    EXPECT_THROW(ws.CreateSkill(bad), InputError) << bad;
  }
  EXPECT_THROW(ws.SkillDir(std::string(65, 'a')), InputError);
  for (const char* good : {"figure-eight", "Alice 2", "lift_v1.2", "7"}) EXPECT_FALSE(NameProblem(good)) << good;
  EXPECT_EQ(ws.TraineeDir("alice"), (root_ / "trainees" / "alice").string());
  try {
    ws.SkillDir("../x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("skill name \"../x\""), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(root_));  // nothing was created on the way
}

TEST_F(WorkspaceTest, CorruptDemoAndModelFilesAreReportedAndSkipped) {
  Workspace ws(root_.string());
  ws.Initialise(HST_ASSETS_DIR);
  const std::string skill = "pull-left-right-forward";
  const int good = ws.LoadSkill(skill).demos.demo_count();
  WriteText(fs::path(ws.DemosDir(skill)) / "demo_99.csv", "t,x,y,z\n0,0,0,0\n0.01,0.1,nonsense,0\n");
  WriteText(fs::path(ws.DemosDir(skill)) / "zz_binary.csv", std::string("\x00\x01\x02garbage", 10));
  WriteText(ws.ModelPath(skill), "{\"features\": [\"t\", \"x\"], \"weights\": [0.5]");
  WriteText(fs::path(ws.DemosDir(skill)) / "notes.md", "not a csv: ignored");
  const SkillContents s = ws.LoadSkill(skill);
  EXPECT_EQ(s.demos.demo_count(), good);
  EXPECT_FALSE(s.model.has_value());
  ASSERT_EQ(s.problems.size(), 3u);
  EXPECT_NE(s.problems[0].find("demo_99.csv"), std::string::npos) << s.problems[0];
  EXPECT_NE(s.problems[0].find(":3"), std::string::npos) << "names the line: " << s.problems[0];
  EXPECT_NE(s.problems[1].find("zz_binary.csv"), std::string::npos) << s.problems[1];
  EXPECT_NE(s.problems[2].find("model.json"), std::string::npos) << s.problems[2];
}

TEST_F(WorkspaceTest, DiscardIsUndoableAndNumbersNeverCollide) {
  Workspace ws(root_.string());
  ws.Initialise(HST_ASSETS_DIR);
  ws.CreateSkill("circle");
  EXPECT_THROW(ws.CreateSkill("circle"), InputError);
  const std::string p1 = ws.NextDemoPath("circle");
  EXPECT_EQ(fs::path(p1).filename(), "demo_01.csv");
  WriteText(p1, "t,x,y,z\n0,0,0,0\n1,0.01,0,0\n");
  const std::string p2 = ws.NextDemoPath("circle");
  EXPECT_EQ(fs::path(p2).filename(), "demo_02.csv");
  WriteText(p2, "t,x,y,z\n0,0,0,0\n1,0.02,0,0\n");

  ws.DiscardDemo("circle", "demo_02");
  EXPECT_EQ(ws.LoadSkill("circle").demos.demo_count(), 1);
  EXPECT_EQ(ws.DiscardedDemos("circle"), (std::vector<std::string>{"demo_02"}));
  // the next recording does not reuse the number of a demo in the trash
  EXPECT_EQ(fs::path(ws.NextDemoPath("circle")).filename(), "demo_03.csv");
  ws.RestoreDemo("circle", "demo_02");
  const SkillContents s = ws.LoadSkill("circle");
  ASSERT_EQ(s.demos.demo_count(), 2);
  EXPECT_DOUBLE_EQ(s.demos.demos[1].values(1, 0), 0.02);
  EXPECT_TRUE(ws.DiscardedDemos("circle").empty());

  ws.RenameDemo("circle", "demo_01", "slow one");
  EXPECT_EQ(ws.LoadSkill("circle").files.back().name, "slow one");
  EXPECT_THROW(ws.RenameDemo("circle", "demo_02", "slow one"), InputError);
  EXPECT_THROW(ws.RenameDemo("circle", "demo_02", "../../x"), InputError);
  EXPECT_THROW(ws.DiscardDemo("circle", "missing"), InputError);
}

TEST_F(WorkspaceTest, ModelAndNotesRoundTripAtomically) {
  Workspace ws(root_.string());
  ws.Initialise(HST_ASSETS_DIR);
  SkillModel model;
  model.features = {"t", "x"};
  model.gmm.weights = Eigen::VectorXd::Constant(2, 0.5);
  model.gmm.means.resize(2, 2);
  model.gmm.means << 0.1, 0.2, 0.3 + 1e-17, -0.4;
  model.gmm.covariances = {Eigen::Matrix2d::Identity() * 0.01, Eigen::Matrix2d::Identity() * 0.02};
  ws.SaveModel("pull-left-right-forward", model);
  ws.SaveNotes("pull-left-right-forward", "hold the grip lightly\n");
  const SkillContents s = ws.LoadSkill("pull-left-right-forward");
  ASSERT_TRUE(s.model.has_value());
  EXPECT_EQ(s.model->gmm.means, model.gmm.means);
  EXPECT_EQ(s.notes, "hold the grip lightly\n");
  for (const auto& entry : fs::directory_iterator(ws.SkillDir("pull-left-right-forward")))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << "no temporary file left";
}

TEST_F(WorkspaceTest, AReadOnlyWorkspaceIsReportedNotFatal) {
  // read-only by permissions (ignored by root), or a workspace under a plain file (fails for anyone)
  fs::path root = root_;
  if (::geteuid() == 0) {
    fs::create_directories(root_);
    std::ofstream(root_ / "plain-file") << "x";
    root = root_ / "plain-file" / "workspace";
  } else {
    fs::create_directories(root_);
    fs::permissions(root_, fs::perms::owner_read | fs::perms::owner_exec);
  }
  Workspace ws(root.string());
  const WorkspaceInit init = ws.Initialise(HST_ASSETS_DIR);
  ASSERT_EQ(init.problems.size(), 1u);
  EXPECT_NE(init.problems[0].find("cannot create"), std::string::npos) << init.problems[0];
  EXPECT_TRUE(ws.SkillNames().empty());
  EXPECT_THROW(ws.CreateSkill("circle"), InputError);
}

}  // namespace
}  // namespace hst::core
