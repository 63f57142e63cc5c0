// The real window: `skilltrainer` under Xvfb (GLX, llvmpipe) against the off-screen render of the
// same frames (OSMesa, llvmpipe). Same Mesa, same UI code: the images must be identical.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/screens/screen_harness.h"

namespace hst::test {
namespace {

// Under ASan the window app reports ~100 bytes leaked from Mesa's GLX/DRI driver, which GLFW
// unloads at exit, so the stack says "<unknown module>" and no suppression can name it
// (tests/lsan.supp). Leak checking is switched off for this child only: the same UI code is
// leak-checked in-process by every off-screen test.
std::string Xvfb() {
  const char* asan = std::getenv("ASAN_OPTIONS");
  return std::string("ASAN_OPTIONS='") + (asan ? asan : "") + ":detect_leaks=0' xvfb-run -a -s \"-screen 0 1280x800x24\" ";
}

bool HaveXvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

int RunCommand(const std::string& command) {
  std::printf("running: %s\n", command.c_str());
  std::fflush(stdout);
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// identical pixels outside the masks; prints the difference when not
::testing::AssertionResult Identical(const std::string& window_png, const cv::Mat& offscreen,
                                     const std::vector<Region>& masks) {
  const cv::Mat window = cv::imread(window_png, cv::IMREAD_COLOR);
  if (window.empty()) return ::testing::AssertionFailure() << "no image at " << window_png;
  ComparePolicy exact;
  exact.chrome = {0, 0.0, 0, 0};
  exact.masks = masks;
  const CompareResult r = CompareImages(offscreen, window, exact);
  if (r.ok) return ::testing::AssertionSuccess();
  const std::string heat = window_png + ".heat.png";
  if (!r.heat.empty()) cv::imwrite(heat, r.heat);
  return ::testing::AssertionFailure() << "window and off-screen images differ\n" << r.message << "  window: " << window_png
                                       << "\n  heat: " << heat;
}

TEST(WindowSmoke, FramesInTheWindowMatchTheOffScreenRender) {
  ASSERT_TRUE(HaveXvfb()) << "xvfb-run is missing (Debian packages xvfb and xauth)";
  const std::string out = TestOutputDir() + "/window_frames.png";
  std::filesystem::remove(out);
  ASSERT_EQ(RunCommand(Xvfb() + "'" + HST_APP_PATH + "' --workspace '' --device '' --screen gallery --size 1280x800 --frames 6 --screenshot '" +
                out + "'"),
            0);
  // off-screen: the same six idle frames (the driver's input starts idle) and the captured seventh
  app::HostOptions options;
  options.scale = 1.0f;
  options.initial = *app::InitialStateFor("gallery");
  app::UiHost host;
  std::string error;
  ASSERT_TRUE(host.Open(options, &error)) << error;
  host.driver().Frames(6);
  const cv::Mat offscreen = ToBgr(host.DriverScreenshot());
  EXPECT_TRUE(Identical(out, offscreen, StandardMasks(host.driver())));
}

TEST(WindowSmoke, AScriptedSessionInTheWindowMatchesTheOffScreenOne) {
  ASSERT_TRUE(HaveXvfb()) << "xvfb-run is missing (Debian packages xvfb and xauth)";
  const std::string script = std::string(HST_TESTS_DIR) + "/scripts/window_smoke.txt";
  const std::string win_dir = TestOutputDir() + "/window_script", off_dir = TestOutputDir() + "/offscreen_script";
  std::filesystem::remove_all(win_dir);
  std::filesystem::create_directories(off_dir);
  ASSERT_EQ(RunCommand(Xvfb() + "'" + HST_APP_PATH + "' --workspace '' --device '' --size 1280x800 --script '" + script +
                "' --out '" + win_dir + "'"),
            0);
  // the window app starts its script without warm-up frames: so does this one
  app::HostOptions options;
  options.scale = 1.0f;
  app::UiHost host;
  std::string error;
  ASSERT_TRUE(host.Open(options, &error)) << error;
  const ui::ScriptReport report = host.RunScript(ui::LoadScript(script), off_dir);
  ASSERT_EQ(report.screenshots.size(), 2u);
  EXPECT_FALSE(host.app().state().forces_enabled);
  for (const char* name : {"plots", "scene"}) {
    const cv::Mat off = cv::imread(off_dir + "/" + name + ".png", cv::IMREAD_COLOR);
    ASSERT_FALSE(off.empty());
    EXPECT_TRUE(Identical(win_dir + "/" + name + ".png", off, StandardMasks(host.driver()))) << name;
  }
}

// teacher mode with a workspace and the simulated Falcon stepped in virtual time: the window and
// the off-screen path see the same ticks, so the grip the mouse hand dragged is in the same place
TEST(WindowSmoke, TeacherModeInTheWindowMatchesTheOffScreenOne) {
  ASSERT_TRUE(HaveXvfb()) << "xvfb-run is missing (Debian packages xvfb and xauth)";
  const std::string script = std::string(HST_TESTS_DIR) + "/scripts/window_teacher.txt";
  const std::string win_dir = TestOutputDir() + "/window_teacher", off_dir = TestOutputDir() + "/offscreen_teacher";
  const std::string win_ws = win_dir + "-workspace", off_ws = off_dir + "-workspace";
  for (const std::string& d : {win_dir, off_dir, win_ws, off_ws}) std::filesystem::remove_all(d);
  std::filesystem::create_directories(off_dir);
  ASSERT_EQ(RunCommand(Xvfb() + "'" + HST_APP_PATH + "' --workspace '" + win_ws +
                       "' --device sim:mouse --skill pull-left-right-forward --size 1280x800 --script '" + script +
                       "' --out '" + win_dir + "'"),
            0);
  app::HostOptions options;
  options.scale = 1.0f;
  options.initial.workspace_dir = off_ws;
  options.initial.assets_dir = HST_ASSETS_DIR;
  options.initial.start_device = "sim:mouse";
  options.initial.teacher.skill.name = "pull-left-right-forward";
  app::UiHost host;
  std::string error;
  ASSERT_TRUE(host.Open(options, &error)) << error;
  const ui::ScriptReport report = host.RunScript(ui::LoadScript(script), off_dir);
  ASSERT_EQ(report.screenshots.size(), 1u);
  const cv::Mat off = cv::imread(off_dir + "/teacher.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(off.empty());
  EXPECT_TRUE(Identical(win_dir + "/teacher.png", off, StandardMasks(host.driver())));
  for (const std::string& d : {win_ws, off_ws}) std::filesystem::remove_all(d);
}

}  // namespace
}  // namespace hst::test
