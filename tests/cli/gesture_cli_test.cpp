// skilltrainer-cli gesture perform / show, end to end.
#include "tests/cli/cli_runner.h"

#include "core/csv_io.h"
#include "core/gesture.h"

namespace hst::cli_test {
namespace {

TEST_F(CliTest, GesturePerformWritesTheDemosTheLibraryDraws) {
  const std::string gesture = Asset("gestures/pull-left-right-forward.json");
  const CliRun run = Run({"gesture", "perform", "--gesture", gesture, "--demos", "3", "--seed", "11", "--rate", "100",
                          "--out", File("d.csv"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = run.Json();
  EXPECT_EQ(j["demos"], 3);
  EXPECT_EQ(j["gesture"], "pull-left-right-forward");
  ASSERT_EQ(j["samples"].size(), 3u);

  // the file holds what the library generates, to the 6 written decimals
  const core::DemoSet file = core::ReadDemoSet(File("d.csv"));
  const core::DemoSet direct =
      core::PerformDemos(core::LoadGesture(gesture), 3, 11, core::HumanVariability(), 100.0);
  ASSERT_EQ(file.demo_count(), 3);
  for (int m = 0; m < 3; ++m) {
    ASSERT_EQ(file.demos[m].samples(), direct.demos[m].samples());
    EXPECT_EQ(j["samples"][m], file.demos[m].samples());
    EXPECT_LT((file.demos[m].values - direct.demos[m].values).cwiseAbs().maxCoeff(), 0.6e-6);
  }
  // the same seed again gives the same bytes
  ASSERT_EQ(Run({"gesture", "perform", "--gesture", gesture, "--demos", "3", "--seed", "11", "--out", File("e.csv")}).exit_code, 0);
  EXPECT_EQ(ReadWhole(File("d.csv")), ReadWhole(File("e.csv")));
}

TEST_F(CliTest, GesturePerformIntoAFolder) {
  const CliRun run = Run({"gesture", "perform", "--gesture", Asset("gestures/lift-push-lower-return.json"), "--demos",
                          "2", "--out", File("demos"), "--folder"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("wrote"), std::string::npos);
  EXPECT_EQ(core::ReadDemoSet(File("demos")).demo_count(), 2);
}

TEST_F(CliTest, GestureShowAndErrors) {
  CliRun run = Run({"gesture", "show", Asset("gestures/lift-push-lower-return.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("push forward"), std::string::npos);
  run = Run({"gesture", "show", Asset("gestures/lift-push-lower-return.json"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.Json()["strokes"].size(), 4u);

  // bad input: exit 3 with the file named; usage errors: exit 2
  std::ofstream(File("bad.json")) << R"({"name": "x", "start_m": [0, 0, 0.5], "strokes": []})";
  run = Run({"gesture", "show", File("bad.json")});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.err.find("bad.json: start_m: outside the Falcon workspace"), std::string::npos) << run.err;
  EXPECT_EQ(Run({"gesture", "perform", "--gesture", File("bad.json")}).exit_code, 2);  // no --out
  EXPECT_EQ(Run({"gesture", "perform", "--gesture", File("bad.json"), "--out", File("o.csv"), "--demos", "0"}).exit_code, 2);
  EXPECT_EQ(Run({"gesture"}).exit_code, 2);
  EXPECT_EQ(Run({"gesture", "perform", "--help"}).exit_code, 0);
}

TEST_F(CliTest, BundledSkillsAreFiveDemosOfEachGesture) {
  for (const char* name : {"pull-left-right-forward", "lift-push-lower-return"}) {
    const core::DemoSet set = core::ReadDemoSet(Skill(name));
    EXPECT_EQ(set.demo_count(), 5) << name;
    EXPECT_EQ(set.channels, (std::vector<std::string>{"x", "y", "z"}));
    for (const core::Demonstration& d : set.demos) {
      EXPECT_GT(d.samples(), 300);  // 100 Hz for several seconds
      EXPECT_LE(d.values.cwiseAbs().maxCoeff(), core::kGestureWorkspaceHalfWidth_m);
    }
  }
}

}  // namespace
}  // namespace hst::cli_test
