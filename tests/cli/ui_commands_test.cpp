// skilltrainer-cli screenshot / ui, end to end through the binary.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

namespace {

struct Result {
  int code = -1;
  std::string out;  // stdout and stderr together
};

Result Cli(const std::string& args) {
  Result r;
  const std::string command = std::string("'") + HST_CLI_PATH + "' " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// width and height from a PNG's IHDR chunk
bool PngSize(const std::string& path, int* w, int* h) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[24] = {};
  if (!in.read(reinterpret_cast<char*>(head), sizeof head)) return false;
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(sig, sig + 8, head)) return false;
  *w = (head[16] << 24) | (head[17] << 16) | (head[18] << 8) | head[19];
  *h = (head[20] << 24) | (head[21] << 16) | (head[22] << 8) | head[23];
  return true;
}

std::string Temp(const std::string& name) {
  const std::string dir = testing::TempDir() + "/hst_ui_cli";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

TEST(ScreenshotCommand, WritesAPngOfTheRequestedSize) {
  const std::string out = Temp("gallery.png");
  std::filesystem::remove(out);
  const Result r = Cli("screenshot --screen gallery --size 640x400 --out '" + out + "' --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 640);
  EXPECT_EQ(j["height"], 400);
  EXPECT_NE(j["gl_renderer"].get<std::string>().find("llvmpipe"), std::string::npos);
  int w = 0, h = 0;
  ASSERT_TRUE(PngSize(out, &w, &h));
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 400);
}

TEST(ScreenshotCommand, BadArgumentsAreUsageErrors) {
  EXPECT_EQ(Cli("screenshot --screen nowhere --out /tmp/x.png").code, 2);
  const Result size = Cli("screenshot --size 12x34 --out /tmp/x.png");
  EXPECT_EQ(size.code, 2);
  EXPECT_NE(size.out.find("1280x800"), std::string::npos) << size.out;
  EXPECT_EQ(Cli("screenshot --screen gallery").code, 2);  // --out is required
}

TEST(ScreenshotCommand, AnUnwritableOutputIsAClearError) {
  const Result r = Cli("screenshot --screen teacher --size 320x200 --out /nonexistent/dir/x.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("/nonexistent/dir/x.png"), std::string::npos) << r.out;
}

TEST(UiCommand, RunsAScriptWithClicksExpectationsAndScreenshots) {
  const std::string script = Temp("ok.txt"), dir = Temp("ok_out");
  std::filesystem::remove_all(dir);
  std::ofstream(script) << "# a short session\n"
                           "screen gallery\n"
                           "expect visible gallery.xyz\n"
                           "click gallery.show_band\n"
                           "expect state gallery.show_band false\n"
                           "key F3\n"
                           "expect state screen device\n"
                           "screenshot \"device\"\n";
  const Result r = Cli("ui --script '" + script + "' --out '" + dir + "' --size 1280x800 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["commands"], 7);
  EXPECT_EQ(j["screen"], "device");
  ASSERT_EQ(j["screenshots"].size(), 1u);
  int w = 0, h = 0;
  EXPECT_TRUE(PngSize(dir + "/device.png", &w, &h));
  EXPECT_EQ(w, 1280);
}

TEST(UiCommand, AFailedExpectationNamesTheLine) {
  const std::string script = Temp("fail.txt");
  std::ofstream(script) << "screen gallery\n\nexpect state screen teacher\n";
  const Result r = Cli("ui --script '" + script + "' --out '" + Temp("fail_out") + "' --size 640x480");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("fail.txt:3:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("got \"gallery\""), std::string::npos) << r.out;
}

TEST(UiCommand, ASyntaxErrorIsBadInputWithFileLineAndColumn) {
  const std::string script = Temp("syntax.txt");
  std::ofstream(script) << "screen gallery\nclick\n";
  Result r = Cli("ui --script '" + script + "' --out '" + Temp("syntax_out") + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("syntax.txt:2:1"), std::string::npos) << r.out;
  std::ofstream(script) << "frames 10\ntype \"unterminated\n";
  r = Cli("ui --script '" + script + "' --out '" + Temp("syntax_out") + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("syntax.txt:2:6: unterminated"), std::string::npos) << r.out;
  EXPECT_EQ(Cli("ui --script /nonexistent.txt --out /tmp/x").code, 3);
}

}  // namespace
