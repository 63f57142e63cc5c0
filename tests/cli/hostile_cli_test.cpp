// Hostile names and files through the command line: every one ends with exit code 3 (bad input)
// and a message naming the name or file, nothing is created for it, and a sentinel folder outside
// the workspace that links point at is left exactly as it was.
#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/cli/cli_runner.h"
#include "tests/support/sentinel_folder.h"

namespace hst::cli_test {
namespace {

namespace fs = std::filesystem;

class HostileCli : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    outside_ = std::make_unique<test::SentinelFolder>(dir_.parent_path() / (dir_.filename().string() + "_outside"));
    fs::create_directories(Ws() + "/skills");
    fs::create_directories(Ws() + "/trainees");
  }
  void TearDown() override {
    EXPECT_EQ(outside_->Changes(), "") << "the sentinel folder outside the workspace was touched";
    outside_.reset();
    CliTest::TearDown();
  }
  std::string Ws() const { return File("ws"); }
  CliRun Train(const std::string& trainee, const std::string& skill, const std::string& device = "sim:novice:average") const {
    // --opt=value, so a name starting with '-' is still a value
    return Run({"train", "--workspace", Ws(), "--trainee=" + trainee, "--skill=" + skill, "--condition", "eyes-open",
                "--phase", "training", "--trials", "1", "--countdown", "0", "--device=" + device});
  }
  // every entry under the workspace, relative, sorted
  std::vector<std::string> WorkspaceEntries() const {
    std::vector<std::string> entries;
    for (const auto& e : fs::recursive_directory_iterator(Ws())) entries.push_back(fs::relative(e.path(), Ws()).string());
    std::sort(entries.begin(), entries.end());
    return entries;
  }
  static void Sparse(const std::string& path, off_t bytes) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, bytes), 0);
    ::close(fd);
  }
  static void Write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

  std::unique_ptr<test::SentinelFolder> outside_;
};

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// a sample of each kind (tests/core/hostile_files_test.cpp runs the whole list through the APIs)
const std::vector<std::string> kHostileNames = {"../x", "../../outside", "a/b", "..", "/tmp/absolute", "\xff\xfe", "CON", "-dash"};

TEST_F(HostileCli, HostileTraineeAndSkillNamesExitWithBadInputAndCreateNothing) {
  for (const std::string& name : kHostileNames) {
    SCOPED_TRACE("name of " + std::to_string(name.size()) + " bytes");
    CliRun run = Train(name, "pull-left-right-forward");
    EXPECT_EQ(run.exit_code, 3) << run.err;
    EXPECT_TRUE(Contains(run.err, "trainee name")) << run.err;
    run = Train("ann", name);
    EXPECT_EQ(run.exit_code, 3) << run.err;
    EXPECT_TRUE(Contains(run.err, "skill name")) << run.err;
    run = Run({"history", "--workspace", Ws(), "--trainee=" + name});
    EXPECT_EQ(run.exit_code, 3) << run.err;
    EXPECT_TRUE(Contains(run.err, "trainee name")) << run.err;
  }
  // an empty name is a usage error (exit 2): CLI11 treats "--trainee=" as a missing value
  const CliRun empty = Train("", "pull-left-right-forward");
  EXPECT_EQ(empty.exit_code, 2) << empty.err;
  EXPECT_TRUE(Contains(empty.err, "required")) << empty.err;
  // not even "ann", whose skill names were all bad, was created
  EXPECT_EQ(WorkspaceEntries(), (std::vector<std::string>{"skills", "trainees"}));
  EXPECT_FALSE(fs::exists(dir_ / "x"));
  EXPECT_FALSE(fs::exists(dir_ / "outside"));
}

TEST_F(HostileCli, ABadDeviceStringLeavesNoSessionBehind) {
  const CliRun run = Train("ann", "pull-left-right-forward", "sim:\xff:nobody");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_FALSE(fs::exists(Ws() + "/trainees/ann/sessions") && !fs::is_empty(Ws() + "/trainees/ann/sessions"))
      << "a session folder was created for a device that does not exist";
}

TEST_F(HostileCli, ASkillLinkedOutsideTheWorkspaceIsRefused) {
  fs::create_symlink(outside_->path(), Ws() + "/skills/evil");
  const CliRun run = Train("ann", "evil");
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_TRUE(Contains(run.err, Ws() + "/skills/evil") && Contains(run.err, "outside the workspace")) << run.err;
}

TEST_F(HostileCli, SessionsLinkedOutsideTheWorkspaceAreRefused) {
  // a first real session makes ann; then her sessions folder is swapped for a link out
  CliRun run = Train("ann", "pull-left-right-forward");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  fs::rename(Ws() + "/trainees/ann/sessions", Ws() + "/trainees/ann/old-sessions");
  fs::create_symlink(outside_->path(), Ws() + "/trainees/ann/sessions");
  run = Train("ann", "pull-left-right-forward");
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_TRUE(Contains(run.err, "trainees/ann/sessions") && Contains(run.err, "outside the workspace")) << run.err;
  run = Run({"history", "--workspace", Ws(), "--trainee", "ann"});
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_TRUE(Contains(run.err, "outside the workspace")) << run.err;
}

TEST_F(HostileCli, HugeAndMisshapenFilesAreBadInputNamingTheFile) {
  const std::string huge_csv = File("huge.csv"), huge_model = File("huge.json"), deep = File("deep.json"),
                    wide = File("wide.csv"), huge_script = File("huge.txt"), huge_gesture = File("gesture.json");
  Sparse(huge_csv, off_t{300} << 20);
  Sparse(huge_model, 40 << 20);
  Sparse(huge_script, 5 << 20);
  Sparse(huge_gesture, 2 << 20);
  Write(deep, std::string(100000, '['));
  std::string header;
  for (int i = 0; i < 20000; ++i) header += "c" + std::to_string(i) + ",";
  Write(wide, header + "t\n");
  struct Case {
    std::vector<std::string> args;
    std::string file, says;
  };
  const std::vector<Case> cases = {
      {{"fit", huge_csv, "--out", File("m.json")}, huge_csv, "larger than the limit"},
      {{"fit", wide, "--out", File("m.json")}, wide + ":1:10001", "more than 10000 fields"},
      {{"reproduce", huge_model, "--out", File("r.csv")}, huge_model, "larger than the limit"},
      {{"reproduce", deep, "--out", File("r.csv")}, deep + ":1", "nested deeper than 64 levels"},
      {{"gesture", "show", huge_gesture}, huge_gesture, "larger than the limit"},
      {{"ui", "--script", huge_script, "--out", File("shots")}, huge_script, "larger than the limit"},
  };
  for (const Case& c : cases) {
    const CliRun run = Run(c.args);
    EXPECT_EQ(run.exit_code, 3) << c.args[0] << ": " << run.err;
    EXPECT_TRUE(Contains(run.err, c.file) && Contains(run.err, c.says)) << c.args[0] << ": " << run.err;
  }
  EXPECT_FALSE(fs::exists(File("m.json")));
  EXPECT_FALSE(fs::exists(File("r.csv")));
}

}  // namespace
}  // namespace hst::cli_test
