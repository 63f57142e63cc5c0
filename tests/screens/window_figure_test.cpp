// RenderFigure in the window app's GL path (GLFW + libGL under Xvfb, mid-frame) draws the same
// pixels as on OSMesa and leaves the caller's state alone (tests/screens/window_figure_main.cpp).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "app/osmesa_context.h"
#include "tests/screens/golden.h"
#include "tests/screens/sample_figure.h"
#include "tests/screens/screen_harness.h"
#include "ui/figure_render.h"

namespace hst::test {
namespace {

TEST(WindowFigure, RendersUnderAWindowContextAsOffScreen) {
  ASSERT_EQ(std::system("command -v xvfb-run >/dev/null 2>&1"), 0) << "xvfb-run is missing (Debian packages xvfb and xauth)";
  const std::string out = TestOutputDir() + "/window_figure.png";
  std::filesystem::remove(out);
  // Mesa's GLX/DRI driver leaks at exit where no suppression can name it: leak checks off for
  // this child only, as for the window app (window_smoke_test.cpp)
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string command = std::string("ASAN_OPTIONS='") + (asan ? asan : "") +
                              ":detect_leaks=0' xvfb-run -a -s \"-screen 0 640x480x24\" '" + HST_WINDOW_FIGURE_PATH +
                              "' '" + out + "'";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;

  app::OsmesaContext gl;
  std::string error;
  ASSERT_TRUE(gl.Create(64, 64, &error)) << error;
  const cv::Mat offscreen = ToBgr(ui::RenderFigure(SampleFigure(), 500, 300));
  const cv::Mat window = cv::imread(out, cv::IMREAD_COLOR);
  ASSERT_EQ(window.cols, 500);
  ASSERT_EQ(window.rows, 300);
  EXPECT_EQ(cv::norm(window, offscreen, cv::NORM_INF), 0.0) << "the window's figure differs from the off-screen one";
}

}  // namespace
}  // namespace hst::test
