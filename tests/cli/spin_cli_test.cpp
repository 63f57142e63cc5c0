// skilltrainer-cli spin ...: end to end through the binary at HST_CLI_PATH.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/cli/cli_runner.h"

namespace hst::cli_test {
namespace {

class SpinCli : public CliTest {};

TEST_F(SpinCli, CatchPrintsOneJsonObjectWithTheTableFields) {
  const CliRun r = Run({"spin", "catch", "--target", "120", "--delay", "0.12", "--trials", "2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.Json();
  EXPECT_EQ(j["target_deg"].get<double>(), 120.0);
  EXPECT_EQ(j["trials"].size(), 2u);
  EXPECT_NEAR(j["mean_final_deg"].get<double>(), 120.0, 3.0);
  EXPECT_LT(j["mean_error_deg"].get<double>(), 3.0);
  EXPECT_GT(j["mean_time_s"].get<double>(), 1.0);
  EXPECT_EQ(j["vision"], "truth");
  EXPECT_EQ(j["profile"], "expert");
}

TEST_F(SpinCli, StudyWritesTheReportAndPrintsTheTables) {
  const std::string dir = File("study");
  const CliRun r = Run({"spin", "study", "--out", dir, "--trials", "1", "--k", "10", "--kmax", "3", "--no-camera", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.Json();
  ASSERT_EQ(j["table_5_1"].size(), 3u);
  for (const auto& row : j["table_5_1"]) {
    for (const char* key : {"target_deg", "mean_final_deg", "mean_time_s", "mean_error_deg"}) EXPECT_TRUE(row.contains(key)) << key;
    EXPECT_NEAR(row["mean_final_deg"].get<double>(), row["target_deg"].get<double>(), 3.0);
  }
  ASSERT_EQ(j["table_5_2"].size(), 3u);
  // gaiting is the slow classical way
  EXPECT_GT(j["table_5_2"][0]["mean_time_s"].get<double>(), 2.0 * j["table_5_1"][0]["mean_time_s"].get<double>());
  // the expert and the three learned profiles, each beside the thesis where it has a number
  ASSERT_EQ(j["table_4_1"].size(), 4u);
  EXPECT_EQ(j["table_4_1"][3]["method"], "HMM/GMRa");
  EXPECT_EQ(j["table_4_1"][3]["thesis"]["median_deg"].get<double>(), 235.0);
  EXPECT_EQ(j["selection"].size(), 3u);
  EXPECT_EQ(j["chosen_K"]["used"].get<int>(), 10);
  EXPECT_GT(j["ilc"]["learned_delay_s"].get<double>(), 0.05);
  for (const char* f : {"report.md", "results.json", "table_4_1.csv", "table_5_1.csv", "table_5_2.csv", "ilc.csv",
                        "selection.csv", "demos.csv", "profile_HMM_GMRa.csv", "fig_catch.png", "fig_ilc.png",
                        "fig_profiles.png", "fig_spin.png", "fig_selection.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  const std::string md = ReadWhole(dir + "/report.md");
  EXPECT_NE(md.find("Table 5.1 analogue"), std::string::npos);
  EXPECT_NE(md.find("| 90 | "), std::string::npos);
}

TEST_F(SpinCli, FitWritesProfilesThatRunPlays) {
  const std::string dir = File("fit");
  const CliRun demos = Run({"spin", "demos", "--out", File("demos.csv"), "--json"});
  ASSERT_EQ(demos.exit_code, 0) << demos.err;
  EXPECT_EQ(demos.Json()["M"].get<int>(), 4);
  const CliRun fit = Run({"spin", "fit", "--demos", File("demos.csv"), "--method", "gmm", "--k", "10", "--out", dir, "--json"});
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const nlohmann::json j = fit.Json();
  ASSERT_EQ(j["profiles"].size(), 1u);
  EXPECT_EQ(j["profiles"][0]["method"], "GMM/GMR");
  EXPECT_GT(j["profiles"][0]["spin_deg"].get<double>(), 90.0);
  const CliRun run = Run({"spin", "run", "--profile", dir + "/profile_GMM_GMR.csv", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NEAR(run.Json()["median_deg"].get<double>(), j["profiles"][0]["spin_deg"].get<double>(), 5.0);
}

TEST_F(SpinCli, BadValuesAreUsageErrorsAndBadFilesAreInputErrors) {
  EXPECT_EQ(Run({"spin", "catch", "--target", "5"}).exit_code, 2);
  EXPECT_EQ(Run({"spin", "catch", "--vision", "webcam"}).exit_code, 2);
  EXPECT_EQ(Run({"spin", "run", "--method", "svm"}).exit_code, 2);
  EXPECT_EQ(Run({"spin"}).exit_code, 2);
  const CliRun bad = Run({"spin", "run", "--model", "/nonexistent/hand.xml"});
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("/nonexistent/hand.xml"), std::string::npos) << bad.err;
  // a CSV that is not a spinning profile
  {
    std::ofstream(File("wrong.csv")) << "t,x,y\n0,1,2\n0.001,1,2\n";
  }
  const CliRun wrong = Run({"spin", "run", "--profile", File("wrong.csv")});
  EXPECT_EQ(wrong.exit_code, 3);
  EXPECT_NE(wrong.err.find("wrong.csv"), std::string::npos) << wrong.err;
}

TEST_F(SpinCli, MarkerRegeneratesTheCommittedTexture) {
  ASSERT_EQ(Run({"spin", "marker", "--out", File("marker.png")}).exit_code, 0);
  EXPECT_EQ(ReadWhole(File("marker.png")), ReadWhole(Asset("spinning/aruco_4x4_50_id0.png")));
}

}  // namespace
}  // namespace hst::cli_test
