// Finding the skill a trainee session is scored against: teacher mode's workspace layout first
// (model.json, else the recorded demos fitted in memory), then the bundled examples.
#include "core/skill_lookup.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "core/workspace.h"

namespace hst::core {
namespace {

namespace fs = std::filesystem;

const std::string kBundled = std::string(HST_ASSETS_DIR) + "/skills";
const std::string kSkill = "pull-left-right-forward";

class SkillLookupTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = (fs::path(::testing::TempDir()) /
             ("hst_lookup_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name()))
                .string();
    fs::remove_all(root_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  std::string root_;
};

TEST_F(SkillLookupTest, ATeacherSkillWithDemosButNoModelIsFittedFromItsDemosFolder) {
  const Workspace workspace(root_);
  ASSERT_TRUE(workspace.Initialise(std::string(HST_ASSETS_DIR)).problems.empty());
  const LocatedSkill skill = LocateSkill(root_, kSkill, kBundled);
  EXPECT_EQ(skill.source, workspace.DemosDir(kSkill));
  EXPECT_NE(skill.note.find("workspace skill's demos (5 demos"), std::string::npos) << skill.note;
  EXPECT_GE(skill.model.K(), 2);
}

TEST_F(SkillLookupTest, ASavedModelIsUsedAsItIs) {
  const Workspace workspace(root_);
  workspace.Initialise(std::string(HST_ASSETS_DIR));
  const SkillModel fitted = LocateSkill(root_, kSkill, kBundled).model;
  workspace.SaveModel(kSkill, fitted);
  const LocatedSkill skill = LocateSkill(root_, kSkill, kBundled);
  EXPECT_EQ(skill.source, workspace.ModelPath(kSkill));
  EXPECT_TRUE(skill.note.empty());
  ASSERT_EQ(skill.model.K(), fitted.K());
  EXPECT_TRUE(skill.model.gmm.means == fitted.gmm.means) << "model.json round-trips exactly";
}

TEST_F(SkillLookupTest, AWorkspaceSkillWithNothingInItIsAnErrorNotTheBundledOne) {
  const Workspace workspace(root_);
  workspace.Initialise("");
  workspace.CreateSkill(kSkill);
  try {
    LocateSkill(root_, kSkill, kBundled);
    FAIL() << "an empty skill was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no model.json and no readable demonstrations"), std::string::npos) << e.what();
  }
}

TEST_F(SkillLookupTest, WithoutAWorkspaceSkillTheBundledExampleIsFittedAndNamed) {
  const LocatedSkill skill = LocateSkill(root_, kSkill, kBundled);
  EXPECT_EQ(skill.source, kBundled + "/" + kSkill + "/demos.csv");
  EXPECT_NE(skill.note.find("bundled example"), std::string::npos) << skill.note;
  const std::vector<std::string> names = SkillNames(root_, kBundled);
  EXPECT_NE(std::find(names.begin(), names.end(), kSkill), names.end());
}

TEST_F(SkillLookupTest, AnUnknownOrHostileNameIsAClearError) {
  EXPECT_THROW(LocateSkill(root_, "../etc", kBundled), InputError);
  try {
    LocateSkill(root_, "no-such-skill", kBundled);
    FAIL() << "an unknown skill was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(kSkill), std::string::npos) << "the message lists the skills: " << e.what();
  }
}

}  // namespace
}  // namespace hst::core
