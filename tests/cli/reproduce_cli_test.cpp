// skilltrainer-cli reproduce / score, end to end, on a model written by hand (another tool's
// minimal file) so these tests do not depend on fit.
#include "tests/cli/cli_runner.h"

#include "core/csv_io.h"

namespace hst::cli_test {
namespace {

// two components over (t, x, y): x rises from 0 to 1 over t in [0, 1], y stays near 2
const char* kMinimalModel = R"({
  "features": ["t", "x", "y"],
  "weights": [0.5, 0.5],
  "means": [[0.25, 0.25, 2.0], [0.75, 0.75, 2.0]],
  "covariances": [[[0.02, 0.02, 0.0], [0.02, 0.0201, 0.0], [0.0, 0.0, 0.01]],
                  [[0.02, 0.02, 0.0], [0.02, 0.0201, 0.0], [0.0, 0.0, 0.01]]]
})";

class ReproduceCli : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    std::ofstream(File("m.json")) << kMinimalModel;
  }
};

TEST_F(ReproduceCli, StepsEvenlySpacedWithBothEndsAndTheIssueHeader) {
  const CliRun run = Run({"reproduce", File("m.json"), "--steps", "7", "--from", "0", "--to", "1.5", "--out",
                          File("g.csv"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = run.Json();
  EXPECT_EQ(j["steps"], 7);
  EXPECT_EQ(j["from"], 0.0);
  EXPECT_EQ(j["to"], 1.5);
  EXPECT_EQ(core::ReadCsvHeader(File("g.csv")),
            (std::vector<std::string>{"t", "mean_x", "mean_y", "cov_x_x", "cov_x_y", "cov_y_y"}));
  const core::DemoSet g = core::ReadDemoSet(File("g.csv"));
  ASSERT_EQ(g.demos[0].samples(), 7);
  EXPECT_EQ(g.demos[0].input(0), 0.0);
  EXPECT_EQ(g.demos[0].input(6), 1.5);
  EXPECT_NEAR(g.demos[0].input(3), 0.75, 1e-15);
  EXPECT_NEAR(g.demos[0].values(3, 0), 0.75, 1e-9);  // on the regression line x = t
  EXPECT_NEAR(g.demos[0].values(3, 1), 2.0, 1e-9);
}

TEST_F(ReproduceCli, DefaultRangeAndOutputSubset) {
  // a minimal file has no training range: the components' input means +- 2 sd, 100 steps
  CliRun run = Run({"reproduce", File("m.json"), "--out", File("g.csv"), "--features", "y", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.Json()["steps"], 100);
  EXPECT_NEAR(run.Json()["from"].get<double>(), 0.25 - 2 * std::sqrt(0.02), 1e-12);
  EXPECT_EQ(core::ReadCsvHeader(File("g.csv")), (std::vector<std::string>{"t", "mean_y", "cov_y_y"}));
  run = Run({"reproduce", File("m.json"), "--out", File("g.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("no training input range"), std::string::npos) << run.out;
}

TEST_F(ReproduceCli, ExitCodesForUsageAndBadInput) {
  EXPECT_EQ(Run({"reproduce", File("m.json"), "--steps", "1", "--out", File("g.csv")}).exit_code, 2);
  EXPECT_EQ(Run({"reproduce", File("m.json"), "--from", "2", "--to", "1", "--out", File("g.csv")}).exit_code, 2);
  EXPECT_EQ(Run({"reproduce", File("m.json"), "--features", "q", "--out", File("g.csv")}).exit_code, 2);
  EXPECT_EQ(Run({"reproduce", File("m.json")}).exit_code, 2);  // --out missing
  const CliRun missing = Run({"reproduce", File("none.json"), "--out", File("g.csv")});
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.err.find("none.json: cannot open"), std::string::npos) << missing.err;
  std::ofstream(File("bad.json")) << R"({"features": ["t", "x"], "weights": [1.0], "means": [[0, 0]],
                                        "covariances": [[[1, 2], [2, 1]]]})";
  const CliRun bad = Run({"reproduce", File("bad.json"), "--out", File("g.csv")});
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("bad.json: covariances[0]: not positive-definite"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(File("g.csv")));
}

TEST_F(ReproduceCli, ScoreReportsEveryKeyAndPerTrialRows) {
  // two trials: one on the expected line, one 0.1 off in y
  std::ofstream(File("trial.csv")) << "demo,t,x,y\n"
                                      "a,0,0,2\na,0.5,0.5,2\na,1,1,2\n"
                                      "b,0,0,2.1\nb,0.5,0.5,2.1\nb,1,1,2.1\n";
  CliRun run = Run({"score", File("m.json"), File("trial.csv"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = run.Json();
  for (const char* key : {"loglik", "loglik_mean", "n", "rmse", "dtw", "duration_error"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["n"], 6);
  EXPECT_TRUE(j["duration_error"].is_null());  // a minimal model knows no duration
  ASSERT_EQ(j["trials"].size(), 2u);
  EXPECT_LT(j["trials"][0]["rmse"].get<double>(), 1e-3);
  EXPECT_NEAR(j["trials"][1]["rmse"].get<double>(), 0.1, 1e-3);
  EXPECT_GT(j["trials"][0]["loglik_mean"].get<double>(), j["trials"][1]["loglik_mean"].get<double>());
  EXPECT_NEAR(j["loglik"].get<double>(),
              j["trials"][0]["loglik"].get<double>() + j["trials"][1]["loglik"].get<double>(), 1e-9);

  // columns mapped by name: a trial with other names needs --features / --input
  std::ofstream(File("other.csv")) << "time,px,py\n0,0,2\n1,1,2\n";
  run = Run({"score", File("m.json"), File("other.csv")});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.err.find("unknown input column 't'"), std::string::npos) << run.err;
  run = Run({"score", File("m.json"), File("other.csv"), "--input", "time", "--features", "px,py"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("log-likelihood"), std::string::npos);
  EXPECT_EQ(Run({"score", File("m.json"), File("other.csv"), "--input", "time", "--features", "px"}).exit_code, 2);
}

}  // namespace
}  // namespace hst::cli_test
