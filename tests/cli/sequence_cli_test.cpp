// skilltrainer-cli align / hmm, end to end on the bundled example skills.
#include "tests/cli/cli_runner.h"

#include "core/csv_io.h"
#include "core/hmm_io.h"

namespace hst::cli_test {
namespace {

TEST_F(CliTest, AlignPutsEveryDemoOnTheReferenceTimeBase) {
  const CliRun run = Run({"align", Skill("pull-left-right-forward"), "--resample", "60", "--out", File("a.csv"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = run.Json();
  const int reference = j["reference"];
  EXPECT_GE(reference, 1);
  EXPECT_LE(reference, 5);
  ASSERT_EQ(j["costs"].size(), 5u);
  EXPECT_EQ(j["costs"][reference - 1], 0.0);
  for (const auto& c : j["costs"]) EXPECT_GE(c.get<double>(), 0.0);
  const core::DemoSet aligned = core::ReadDemoSet(File("a.csv"));
  ASSERT_EQ(aligned.demo_count(), 5);
  for (const core::Demonstration& d : aligned.demos) {
    EXPECT_EQ(d.samples(), 60);
    EXPECT_EQ(d.input, aligned.demos[reference - 1].input);
  }
  // a chosen reference, human output, usage errors
  CliRun chosen = Run({"align", Skill("pull-left-right-forward"), "--reference", "3", "--out", File("b.csv")});
  ASSERT_EQ(chosen.exit_code, 0) << chosen.err;
  EXPECT_NE(chosen.out.find("to demo 3"), std::string::npos) << chosen.out;
  EXPECT_EQ(Run({"align", Skill("pull-left-right-forward"), "--reference", "9", "--out", File("b.csv")}).exit_code, 2);
  EXPECT_EQ(Run({"align", Skill("pull-left-right-forward"), "--reference", "two", "--out", File("b.csv")}).exit_code, 2);
  EXPECT_EQ(Run({"align", File("none.csv"), "--out", File("b.csv")}).exit_code, 3);
}

TEST_F(CliTest, HmmRunsExactlyMaxIterWithTolZeroAndWritesAFileThatLoads) {
  const CliRun run = Run({"hmm", Skill("lift-push-lower-return"), "--k", "5", "--resample", "40", "--tol", "0",
                          "--max-iter", "6", "--out", File("h.json"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = run.Json();
  EXPECT_EQ(j["iterations"], 6);
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_TRUE(j["loglik"].is_number());
  EXPECT_EQ(j["n"], 200);
  const core::HmmSkillModel h = core::LoadHmmSkillModel(File("h.json"));
  EXPECT_EQ(h.K(), 5);
  EXPECT_EQ(h.features, (std::vector<std::string>{"t", "x", "y", "z"}));
  // left-right: nothing below the diagonal
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < i; ++k) EXPECT_EQ(h.hmm.transition(i, k), 0.0);

  EXPECT_EQ(Run({"hmm", Skill("lift-push-lower-return"), "--k", "5", "--topology", "circle", "--out", File("h.json")}).exit_code, 2);
  EXPECT_EQ(Run({"hmm", Skill("lift-push-lower-return"), "--out", File("h.json")}).exit_code, 2);  // --k missing
  EXPECT_EQ(Run({"hmm", Skill("lift-push-lower-return"), "--k", "5", "--features", "w", "--out", File("h.json")}).exit_code, 3);
}

TEST_F(CliTest, GmraReproducesTheGestureFromTheHmmsForwardVariable) {
  ASSERT_EQ(Run({"hmm", Skill("pull-left-right-forward"), "--k", "6", "--resample", "40", "--smooth", "4", "--time",
                 "step", "--out", File("h.json")})
                .exit_code,
            0);
  // two query sequences: the 40 steps, and the first 10 again
  std::string text = "demo,t\n";
  for (int i = 1; i <= 40; ++i) text += "a," + std::to_string(i) + "\n";
  for (int i = 1; i <= 10; ++i) text += "b," + std::to_string(i) + "\n";
  std::ofstream(File("in.csv")) << text;
  const CliRun run = Run({"gmra", File("h.json"), File("in.csv"), "--out", File("o.csv"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.Json()["rows"], 50);
  EXPECT_EQ(run.Json()["sequences"], 2);
  const std::vector<std::string> header = core::ReadCsvHeader(File("o.csv"));
  EXPECT_EQ(header.front(), "demo");
  EXPECT_EQ(header[2], "mean_x");
  EXPECT_EQ(header.size(), 2u + 3u + 6u);

  // the reproduction follows the demos: at the last step it is near where the gesture ends
  const core::DemoSet out = core::ReadDemoSet(File("o.csv"));
  const core::DemoSet demos = core::ReadDemoSet(Skill("pull-left-right-forward"));
  double end_x = 0.0;
  for (const core::Demonstration& d : demos.demos) end_x += d.values(d.samples() - 1, 0) / demos.demo_count();
  EXPECT_NEAR(out.demos[0].values(39, 0), end_x, 0.005);  // within 5 mm of the demos' mean end (x)
  // and the second sequence, restarted, equals the first one's first 10 rows
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(out.demos[1].values(i, 0), out.demos[0].values(i, 0), 1e-12);

  EXPECT_EQ(Run({"gmra", File("h.json"), File("in.csv"), "--out", File("o.csv"), "--features", "w"}).exit_code, 2);
  EXPECT_EQ(Run({"gmra", File("h.json"), File("in.csv"), "--out", File("o.csv"), "--input", "time"}).exit_code, 3);
  std::ofstream(File("m.json")) << R"({"features": ["t", "x"], "weights": [1.0], "means": [[0, 0]], "covariances": [[[1, 0], [0, 1]]]})";
  const CliRun wrong = Run({"gmra", File("m.json"), File("in.csv"), "--out", File("o.csv")});
  EXPECT_EQ(wrong.exit_code, 3);
  EXPECT_NE(wrong.err.find("this is a GMM model file"), std::string::npos) << wrong.err;
}

}  // namespace
}  // namespace hst::cli_test
