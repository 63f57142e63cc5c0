// skilltrainer-cli spin ...: end to end through the binary at HST_CLI_PATH.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct CliRun {
  int exit_code = -1;
  std::string out;
};

// run the CLI with arguments (stderr into a file next to the test's temp dir)
CliRun Cli(const std::string& args, std::string* err = nullptr) {
  const std::string err_path = ::testing::TempDir() + "/spin_cli_stderr.txt";
  const std::string cmd = std::string(HST_CLI_PATH) + " " + args + " 2>" + err_path;
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (err) {
    err->clear();
    if (FILE* f = std::fopen(err_path.c_str(), "r")) {
      while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) err->append(buf.data(), n);
      std::fclose(f);
    }
  }
  return r;
}

TEST(SpinCli, CatchPrintsOneJsonObjectWithTheTableFields) {
  const CliRun r = Cli("spin catch --target 120 --delay 0.12 --trials 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["target_deg"].get<double>(), 120.0);
  EXPECT_EQ(j["trials"].size(), 2u);
  EXPECT_NEAR(j["mean_final_deg"].get<double>(), 120.0, 3.0);
  EXPECT_LT(j["mean_error_deg"].get<double>(), 3.0);
  EXPECT_GT(j["mean_time_s"].get<double>(), 1.0);
  EXPECT_EQ(j["vision"], "truth");
}

TEST(SpinCli, StudyWritesTheReportAndPrintsTheTables) {
  const std::string dir = ::testing::TempDir() + "/spin_study_cli";
  std::filesystem::remove_all(dir);
  const CliRun r = Cli("spin study --out " + dir + " --trials 1 --no-camera --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["table_5_1"].size(), 3u);
  for (const auto& row : j["table_5_1"]) {
    for (const char* key : {"target_deg", "mean_final_deg", "mean_time_s", "mean_error_deg"})
      EXPECT_TRUE(row.contains(key)) << key;
    EXPECT_NEAR(row["mean_final_deg"].get<double>(), row["target_deg"].get<double>(), 3.0);
  }
  ASSERT_EQ(j["table_5_2"].size(), 3u);
  // gaiting is the slow classical way
  EXPECT_GT(j["table_5_2"][0]["mean_time_s"].get<double>(), 2.0 * j["table_5_1"][0]["mean_time_s"].get<double>());
  EXPECT_FALSE(j["table_4_1"].empty());
  EXPECT_GT(j["ilc"]["learned_delay_s"].get<double>(), 0.05);
  for (const char* f : {"report.md", "results.json", "table_4_1.csv", "table_5_1.csv", "table_5_2.csv", "ilc.csv",
                        "demos.csv", "fig_catch.png", "fig_ilc.png", "fig_profiles.png", "fig_spin.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  std::filesystem::remove_all(dir);
}

TEST(SpinCli, BadValuesAreUsageErrorsAndBadFilesAreInputErrors) {
  std::string err;
  EXPECT_EQ(Cli("spin catch --target 5", &err).exit_code, 2);
  EXPECT_EQ(Cli("spin catch --vision webcam", &err).exit_code, 2);
  EXPECT_EQ(Cli("spin", &err).exit_code, 2);
  const CliRun bad = Cli("spin run --model /nonexistent/hand.xml", &err);
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(err.find("/nonexistent/hand.xml"), std::string::npos) << err;
}

TEST(SpinCli, MarkerRegeneratesTheCommittedTexture) {
  const std::string png = ::testing::TempDir() + "/marker.png";
  ASSERT_EQ(Cli("spin marker --out " + png).exit_code, 0);
  const auto committed = std::filesystem::file_size(std::string(HST_ASSETS_DIR) + "/spinning/aruco_4x4_50_id0.png");
  EXPECT_EQ(std::filesystem::file_size(png), committed);
  std::remove(png.c_str());
}

}  // namespace
