// skilltrainer-cli fit / select / demo, end to end on the bundled skills; fit's model goes back
// through reproduce and score.
#include "tests/cli/cli_runner.h"

#include "core/csv_io.h"
#include "core/model_io.h"

namespace hst::cli_test {
namespace {

const std::vector<std::string> kPaper = {"--resample", "40", "--smooth", "4", "--time", "step"};

std::vector<std::string> With(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

using LearningCli = CliTest;

TEST_F(LearningCli, FitWritesAModelThatReproduceAndScoreAccept) {
  const std::string demos = Skill("pull-left-right-forward");
  CliRun run = Run(With({"fit", demos, "--out", File("m.json"), "--json"}, kPaper));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json fit = run.Json();
  for (const char* key : {"K", "loglik", "loglik_mean", "bic", "iterations", "seconds"})
    EXPECT_TRUE(fit.contains(key)) << key;
  const int K = fit["K"];
  EXPECT_GE(K, 3);  // three strokes
  EXPECT_EQ(fit["selection"]["chosen"]["direction"], 3);
  EXPECT_EQ(fit["n"], 200);
  EXPECT_NEAR(fit["loglik_mean"].get<double>() * 200.0, fit["loglik"].get<double>(), 1e-6);

  // the file holds what the summary says
  const core::SkillModel model = core::LoadSkillModel(File("m.json"));
  EXPECT_EQ(model.K(), K);
  EXPECT_EQ(model.features, (std::vector<std::string>{"t", "x", "y", "z"}));
  EXPECT_EQ(model.preprocessing.resample, 40);
  EXPECT_EQ(model.selection->method, "auto");
  EXPECT_EQ(model.training->loglik, fit["loglik"].get<double>());

  // reproduce spans the training inputs, the steps 1..40
  run = Run({"reproduce", File("m.json"), "--steps", "40", "--out", File("g.csv"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.Json()["from"], 1.0);
  EXPECT_EQ(run.Json()["to"], 40.0);
  const core::DemoSet g = core::ReadDemoSet(File("g.csv"));
  ASSERT_EQ(g.demos[0].samples(), 40);
  // the gesture pulls left (y < start) before it sweeps right: the reproduction does too
  const Eigen::VectorXd y = g.demos[0].values.col(1);
  Eigen::Index lowest = 0, highest = 0;
  y.minCoeff(&lowest);
  y.maxCoeff(&highest);
  EXPECT_LT(y.minCoeff(), -0.02);
  EXPECT_GT(y.maxCoeff(), 0.02);
  EXPECT_LT(lowest, highest);

  // the teacher's own demos score what the fit expects
  run = Run({"score", File("m.json"), demos, "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NEAR(run.Json()["loglik_mean"].get<double>(), fit["expected_loglik_mean"].get<double>(), 1e-9);
  EXPECT_NEAR(run.Json()["loglik"].get<double>(), fit["loglik"].get<double>(), 1e-6);
  EXPECT_EQ(run.Json()["n"], 200);
}

TEST_F(LearningCli, FitHonoursAGivenKAndExactIterationCounts) {
  const std::string demos = Skill("lift-push-lower-return");
  CliRun run =
      Run(With({"fit", demos, "--k", "6", "--tol", "0", "--max-iter", "9", "--out", File("m.json"), "--json"}, kPaper));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.Json()["K"], 6);
  EXPECT_EQ(run.Json()["iterations"], 9);
  EXPECT_EQ(run.Json()["converged"], false);
  EXPECT_EQ(run.Json()["selection"]["method"], "fixed");
  EXPECT_EQ(core::LoadSkillModel(File("m.json")).K(), 6);

  // the same seed gives the same model; a start from that file continues EM from it
  run = Run(With({"fit", demos, "--k", "6", "--tol", "0", "--max-iter", "9", "--out", File("again.json")}, kPaper));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(core::LoadSkillModel(File("m.json")).gmm.means, core::LoadSkillModel(File("again.json")).gmm.means);
  EXPECT_EQ(core::LoadSkillModel(File("m.json")).gmm.weights, core::LoadSkillModel(File("again.json")).gmm.weights);
  run = Run(With({"fit", demos, "--init", File("m.json"), "--out", File("cont.json"), "--json"}, kPaper));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.Json()["K"], 6);
  EXPECT_EQ(run.Json()["init"], "file");
  EXPECT_GE(run.Json()["loglik"].get<double>(), core::LoadSkillModel(File("m.json")).training->loglik - 1e-9);

  // the human-readable summary
  run = Run(With({"fit", demos, "--k", "2", "--out", File("two.json")}, kPaper));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("K         2 (fixed)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("wrote     " + File("two.json")), std::string::npos) << run.out;
}

TEST_F(LearningCli, FitUsageAndBadInputExitCodes) {
  const std::string demos = Skill("pull-left-right-forward");
  EXPECT_EQ(Run({"fit", demos}).exit_code, 2);  // --out missing
  EXPECT_EQ(Run({"fit", demos, "--k", "0", "--out", File("m.json")}).exit_code, 2);
  EXPECT_EQ(Run({"fit", demos, "--k", "3x", "--out", File("m.json")}).exit_code, 2);
  EXPECT_EQ(Run({"fit", demos, "--k", "3", "--select", "bic", "--out", File("m.json")}).exit_code, 2);
  EXPECT_EQ(Run({"fit", demos, "--select", "median", "--out", File("m.json")}).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(File("m.json")));

  CliRun run = Run({"fit", File("none.csv"), "--out", File("m.json")});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.err.find("none.csv"), std::string::npos) << run.err;

  std::ofstream(File("bad.csv")) << "demo,t,x\n1,0,0\n1,1,abc\n";
  run = Run({"fit", File("bad.csv"), "--out", File("m.json")});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.err.find("bad.csv:3:3"), std::string::npos) << run.err;

  // more components than points
  std::ofstream(File("tiny.csv")) << "demo,t,x\n1,0,0\n1,1,1\n1,2,0\n";
  run = Run({"fit", File("tiny.csv"), "--k", "5", "--out", File("m.json")});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.err.find("more components than the 3 points"), std::string::npos) << run.err;

  // a start whose columns are not the data's
  std::ofstream(File("other.json")) << R"({"features": ["t", "q"], "weights": [1.0], "means": [[0, 0]],
                                          "covariances": [[[1, 0], [0, 1]]]})";
  run = Run({"fit", File("tiny.csv"), "--init", File("other.json"), "--out", File("m.json")});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.err.find("other.json"), std::string::npos) << run.err;
  EXPECT_EQ(Run({"fit", File("tiny.csv"), "--init", File("other.json"), "--select", "bic", "--out", File("m.json")}).exit_code, 2);
  EXPECT_NE(run.err.find("differ from the data's columns (t,x)"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(File("m.json")));
}

TEST_F(LearningCli, SelectReportsEveryStrategy) {
  const std::string demos = Skill("pull-left-right-forward");
  CliRun run = Run(With({"select", demos, "--kmax", "8", "--json"}, kPaper));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = run.Json();
  ASSERT_EQ(j["table"].size(), 8u);
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(j["table"][k]["K"], k + 1);
    for (const char* key : {"loglik", "aic", "bic", "caic", "bic_lambda"}) EXPECT_TRUE(j["table"][k].contains(key));
  }
  // the argmins are those of the table
  int bic_argmin = 1;
  for (int k = 0; k < 8; ++k)
    if (j["table"][k]["bic"].get<double>() < j["table"][bic_argmin - 1]["bic"].get<double>()) bic_argmin = k + 1;
  EXPECT_EQ(j["chosen"]["bic"], bic_argmin);
  for (const char* key : {"aic", "caic", "bic_lambda", "direction", "incremental"}) EXPECT_TRUE(j["chosen"].contains(key));
  EXPECT_EQ(j["direction"]["K"], 3);
  EXPECT_EQ(j["direction"]["counts"].size(), 5u);
  EXPECT_GE(j["incremental"]["K"].get<int>(), 1);
  EXPECT_EQ(j["n"], 200);
  EXPECT_EQ(j["D"], 4);

  // a single strategy: its K is the one chosen
  run = Run(With({"select", demos, "--kmax", "8", "--select", "direction", "--json"}, kPaper));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.Json()["K"], 3);

  run = Run(With({"select", demos, "--kmax", "6"}, kPaper));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("log-likelihood"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("direction changes   K = 3"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("chosen (auto)"), std::string::npos) << run.out;

  EXPECT_EQ(Run({"select", demos, "--init", "m.json"}).exit_code, 2);
  EXPECT_EQ(Run({"select", File("none.csv")}).exit_code, 3);
}

TEST_F(LearningCli, DemoLearnsBothBundledSkills) {
  CliRun run = Run({"demo", "--assets", HST_ASSETS_DIR, "--json", "--out", File("out")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = run.Json();
  ASSERT_EQ(j["skills"].size(), 2u);
  for (const nlohmann::json& s : j["skills"]) {
    const std::string name = s["name"];
    const int strokes = name == "lift-push-lower-return" ? 4 : 3;
    EXPECT_EQ(s["chosen"]["direction"], strokes) << name;
    EXPECT_GE(s["K"].get<int>(), strokes) << name;
    ASSERT_EQ(s["scores"]["demos"].size(), 5u);
    // the teacher's demos score near the expected level; a shifted, slow copy and a novice lower
    const double expected = s["expected_loglik_mean"];
    for (const nlohmann::json& d : s["scores"]["demos"]) EXPECT_LT(std::abs(d["loglik_mean"].get<double>() - expected), 3.0);
    EXPECT_LT(s["scores"]["perturbed"]["loglik_mean"].get<double>(), expected - 1.0) << name;
    EXPECT_GT(s["scores"]["perturbed"]["duration_error"].get<double>(), 0.5) << name;  // 25 % slower
    ASSERT_TRUE(s["scores"].contains("novice")) << name;
    EXPECT_LT(s["scores"]["novice"]["loglik_mean"].get<double>(), expected) << name;
    EXPECT_EQ(core::LoadSkillModel(File("out/" + name + "/model.json")).K(), s["K"].get<int>());
    EXPECT_EQ(core::ReadDemoSet(File("out/" + name + "/reproduction.csv")).demos[0].samples(), 40);
  }

  run = Run({"demo", "--assets", HST_ASSETS_DIR});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("== pull-left-right-forward"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("== lift-push-lower-return"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("the teacher's expected score"), std::string::npos) << run.out;

  run = Run({"demo", "--assets", File("nowhere")});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.err.find("nowhere/skills"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace hst::cli_test
