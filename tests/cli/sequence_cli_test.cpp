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

}  // namespace
}  // namespace hst::cli_test
