// Running skilltrainer-cli (HST_CLI_PATH) from end-to-end tests: exit code, stdout, stderr.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace hst::cli_test {

struct CliRun {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
  nlohmann::json Json() const { return nlohmann::json::parse(out); }
};

inline std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// a per-test scratch folder
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("hst_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string File(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Asset(const std::string& relative) { return std::string(HST_ASSETS_DIR) + "/" + relative; }
  static std::string Skill(const std::string& name) { return Asset("skills/" + name + "/demos.csv"); }

  // run the CLI with arguments (no shell: each argument is passed as is)
  CliRun Run(const std::vector<std::string>& args) const {
    const std::string out_path = File(".stdout"), err_path = File(".stderr");
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (!std::freopen(out_path.c_str(), "w", stdout) || !std::freopen(err_path.c_str(), "w", stderr)) std::_Exit(127);
      std::vector<char*> argv;
      std::string program = HST_CLI_PATH;
      argv.push_back(program.data());
      std::vector<std::string> copy = args;
      for (std::string& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(program.c_str(), argv.data());
      std::_Exit(127);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    CliRun run;
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    run.out = ReadWhole(out_path);
    run.err = ReadWhole(err_path);
    return run;
  }

  std::filesystem::path dir_;
};

}  // namespace hst::cli_test
