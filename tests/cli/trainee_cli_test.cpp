// skilltrainer-cli train | history | study paper, end to end on the built binary.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <thread>

#include "tests/cli/cli_runner.h"
#include "tests/cli/png_file.h"

namespace hst::cli_test {
namespace {

namespace fs = std::filesystem;

class TraineeCli : public CliTest {
 protected:
  std::vector<std::string> Train(const std::string& trainee, const std::string& condition, const std::string& phase,
                                 int trials, const std::string& device = "sim:novice:average:3") const {
    return {"train",   "--workspace", File("ws"),  "--trainee", trainee, "--skill", "pull-left-right-forward",
            "--condition", condition, "--phase", phase, "--trials", std::to_string(trials),
            "--device", device, "--countdown", "0.5", "--json"};
  }
};

TEST_F(TraineeCli, TrainPrintsEveryTrialsScoresAndStoresTheSession) {
  const CliRun run = Run(Train("ann", "eyes-open", "training", 2));
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const auto j = run.Json();
  ASSERT_EQ(j["trials"].size(), 2u);
  for (const auto& t : j["trials"]) {
    for (const char* key : {"loglik_mean", "rmse", "dtw", "duration_error", "expected_loglik_mean"})
      EXPECT_TRUE(t.contains(key) && t[key].is_number()) << key << " in " << t.dump();
    EXPECT_LT(t["rmse"].get<double>(), 0.005);  // guided: within a few mm of the GMR mean
  }
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_NE(j["note"].get<std::string>().find("bundled"), std::string::npos);
  const fs::path folder = j["folder"].get<std::string>();
  for (const char* f : {"session.json", "model.json", "trial_001.csv", "trial_001.json", "trial_002.json"})
    EXPECT_TRUE(fs::exists(folder / f)) << f;
  EXPECT_TRUE(fs::exists(fs::path(File("ws")) / "trainees" / "ann" / "profile.json"));

  // the human-readable form names the trial and the teacher's score
  std::vector<std::string> args = Train("ann", "eyes-closed", "playback", 1);
  args.pop_back();
  const CliRun human = Run(args);
  ASSERT_EQ(human.exit_code, 0) << human.err;
  EXPECT_NE(human.out.find("trial 1: log-likelihood"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("(teacher "), std::string::npos) << human.out;
}

TEST_F(TraineeCli, BadValuesAreUsageOrInputErrors) {
  std::vector<std::string> args = Train("ann", "eyes-open", "training", 1);
  args[8] = "blindfolded";  // --condition
  EXPECT_EQ(Run(args).exit_code, 2);
  const CliRun bad_name = Run(Train("../evil", "eyes-open", "training", 1));
  EXPECT_EQ(bad_name.exit_code, 3);
  EXPECT_NE(bad_name.err.find("trainee name"), std::string::npos) << bad_name.err;
  args = Train("ann", "eyes-open", "training", 1);
  args[6] = "juggling";  // --skill
  const CliRun no_skill = Run(args);
  EXPECT_EQ(no_skill.exit_code, 3);
  EXPECT_NE(no_skill.err.find("lift-push-lower-return"), std::string::npos) << no_skill.err;
  EXPECT_EQ(Run(Train("ann", "eyes-open", "training", 1, "sim:novice:sleepy")).exit_code, 3);
}

TEST_F(TraineeCli, AKilledSessionResumesWhereItStopped) {
  // start a long session and kill it (SIGKILL: no clean-up) once three trials are stored
  std::vector<std::string> args = Train("bea", "eyes-open", "training", 40);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) std::_Exit(127);
    std::vector<char*> argv;
    std::string program = HST_CLI_PATH;
    argv.push_back(program.data());
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    std::_Exit(127);
  }
  const fs::path sessions = fs::path(File("ws")) / "trainees" / "bea" / "sessions";
  const fs::path folder = sessions / "0001-pull-left-right-forward-training-eyes-open";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(folder / "trial_003.json") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the session ended before it could be killed";
  ASSERT_TRUE(fs::exists(folder / "trial_003.json"));

  // the history reads what was stored; the resumed session continues after the last stored trial
  const CliRun before = Run({"history", "--workspace", File("ws"), "--trainee", "bea", "--json"});
  ASSERT_EQ(before.exit_code, 0) << before.err;
  const std::size_t stored = before.Json()["trials"].size();
  EXPECT_GE(stored, 3u);
  args = Train("bea", "eyes-open", "training", 40);
  args.insert(args.end() - 1, "--resume");
  const CliRun resumed = Run(args);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto j = resumed.Json();
  EXPECT_EQ(j["session"].get<std::string>(), folder.filename().string());
  EXPECT_EQ(j["trials"].size(), 40u);
  EXPECT_EQ(j["trials"][stored]["trial"].get<int>(), static_cast<int>(stored) + 1);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(std::distance(fs::directory_iterator(sessions), fs::directory_iterator()), 1);
}

TEST_F(TraineeCli, HistoryExportsCsvAndComparesTheConditions) {
  ASSERT_EQ(Run(Train("cy", "eyes-open", "training", 2)).exit_code, 0);
  ASSERT_EQ(Run(Train("cy", "eyes-closed", "training", 2)).exit_code, 0);
  const CliRun h = Run({"history", "--workspace", File("ws"), "--trainee", "cy", "--csv", File("cy.csv"), "--json"});
  ASSERT_EQ(h.exit_code, 0) << h.err;
  const auto j = h.Json();
  EXPECT_EQ(j["trials"].size(), 4u);
  ASSERT_EQ(j["comparisons"].size(), 1u);
  const auto& c = j["comparisons"][0];
  const double open = c["eyes_open_mean"], closed = c["eyes_closed_mean"];
  EXPECT_DOUBLE_EQ(c["relative_difference"].get<double>(), (open - closed) / std::abs(closed));
  const std::string csv = ReadWhole(File("cy.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_EQ(csv.rfind("trainee,session,skill,phase,condition,trial,loglik_mean", 0), 0u);

  // a corrupt trial file is reported and skipped, not fatal
  const fs::path bad = fs::path(File("ws")) / "trainees" / "cy" / "sessions" /
                       "0001-pull-left-right-forward-training-eyes-open" / "trial_002.json";
  { std::ofstream(bad) << "{\"schema_version\": 1,\n\"kind\": "; }
  const CliRun after = Run({"history", "--workspace", File("ws"), "--trainee", "cy"});
  EXPECT_EQ(after.exit_code, 0) << after.err;
  EXPECT_NE(after.err.find(bad.string()), std::string::npos) << after.err;
  EXPECT_NE(after.out.find("3 stored trials"), std::string::npos) << after.out;
  EXPECT_EQ(Run({"history", "--workspace", File("ws"), "--trainee", "nobody"}).exit_code, 3);
}

TEST_F(TraineeCli, TheStudyReproducesThePapersComparison) {
  const CliRun run = Run({"study", "paper", "--out", File("study"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = run.Json();
  ASSERT_EQ(j["gestures"].size(), 2u);
  for (const auto& g : j["gestures"]) {
    // the sign the scripted novice implies: eyes-open practice gives better unguided attempts
    EXPECT_GT(g["playback_difference"].get<double>(), 0.0) << g["gesture"];
    // practice helps: unguided after training beats unguided before any
    EXPECT_GT(g["playback_open"].get<double>(), g["before_practice_mean"].get<double>());
    // guided trials score higher than unguided ones
    EXPECT_GT(g["training_open"].get<double>(), g["playback_open"].get<double>());
    EXPECT_EQ(g["novices"].size(), 14u);
  }
  // the paper's gesture 2 (pull left, right, forward: three strokes) is modelled with a few components
  EXPECT_GE(j["gestures"][1]["K"].get<int>(), 3);
  for (const char* f : {"summary.md", "selection_runs.csv", "novices.csv", "study.json"})
    EXPECT_TRUE(fs::exists(fs::path(File("study")) / f)) << f;
  const std::string md = ReadWhole(File("study/summary.md"));
  EXPECT_NE(md.find("| direction-change K |"), std::string::npos);
  EXPECT_NE(md.find("+57.0 %"), std::string::npos);  // the paper's figure beside ours
  EXPECT_TRUE(fs::exists(fs::path(File("study")) / "workspace" / "trainees" / "novice-1-average"));

  // the figures: listed, linked from summary.md, decodable, of their size, and showing their series
  // in the plot widget's palette (Okabe-Ito: orange, bluish green, blue, vermillion)
  ASSERT_EQ(j["figures"].size(), 8u) << j["figures"];
  struct Expected {
    std::string prefix;
    int width, height;
    std::vector<std::array<int, 3>> colors;
  };
  const std::vector<Expected> expected = {
      {"fig10_falcon_alone_", 960, 900, {{230, 159, 0}, {0, 158, 115}}},  // the Falcon, the GMR
      {"fig11_training_", 960, 540, {{0, 114, 178}, {213, 94, 0}, {240, 228, 66}}},  // open, closed, expected
      {"fig12_playback_", 960, 540, {{0, 114, 178}, {213, 94, 0}, {240, 228, 66}}},
      {"tables_selection_", 960, 420, {{0, 158, 115}, {204, 121, 167}}}};
  for (const std::string gesture : {"lift-push-lower-return", "pull-left-right-forward"}) {
    for (const Expected& e : expected) {
      const std::string file = e.prefix + gesture + ".png";
      EXPECT_NE(md.find("](" + file + ")"), std::string::npos) << file;
      const PngFile png = ReadPngFile(File("study/" + file));
      ASSERT_TRUE(png.ok) << file;
      EXPECT_EQ(png.width, e.width) << file;
      EXPECT_EQ(png.height, e.height) << file;
      for (const auto& c : e.colors) EXPECT_GT(CountColor(png, c[0], c[1], c[2]), 150) << file << " lacks a series colour";
    }
  }
}

TEST_F(TraineeCli, AFigureThatCannotBeWrittenIsReportedAndTheTablesStay) {
  // a folder where the first figure of gesture 2 would go: its PNG cannot be written
  const std::string blocked = "fig10_falcon_alone_pull-left-right-forward.png";
  fs::create_directories(fs::path(File("study")) / blocked);
  const CliRun run = Run({"study", "paper", "--out", File("study"), "--training-trials", "1", "--playback-trials", "1"});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("cannot write " + File("study/" + blocked)), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("--no-figures"), std::string::npos) << run.err;
  for (const char* f : {"summary.md", "selection_runs.csv", "novices.csv", "study.json"})
    EXPECT_TRUE(fs::exists(fs::path(File("study")) / f)) << f;
  // the figures before the failure are written and linked, the summary says what is missing
  const std::string md = ReadWhole(File("study/summary.md"));
  EXPECT_NE(md.find("**Figures missing:** cannot write"), std::string::npos);
  EXPECT_NE(md.find("](fig12_playback_lift-push-lower-return.png)"), std::string::npos);
  EXPECT_EQ(md.find("](fig11_training_pull-left-right-forward.png)"), std::string::npos);
  EXPECT_TRUE(ReadPngFile(File("study/fig12_playback_lift-push-lower-return.png")).ok);
}

TEST_F(TraineeCli, TheStudyWithoutFiguresWritesTheTablesAndNoPngs) {
  const CliRun run = Run({"study", "paper", "--out", File("study"), "--training-trials", "1", "--playback-trials", "1",
                          "--no-figures", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.Json()["figures"].empty());
  EXPECT_TRUE(fs::exists(File("study/summary.md")));
  EXPECT_EQ(ReadWhole(File("study/summary.md")).find(".png"), std::string::npos);
  for (const auto& entry : fs::directory_iterator(File("study"))) EXPECT_NE(entry.path().extension(), ".png") << entry.path();
}

}  // namespace
}  // namespace hst::cli_test
