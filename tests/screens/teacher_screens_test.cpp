// Teacher mode off-screen: the whole scripted teacher session (tests/scripts/teacher_session.txt,
// what scripts/run does without a display) on the simulated Falcon with the scripted expert, then
// what a person would see: the demo drawn while it is recorded, the GMR tube and the BIC curve
// after the fit, and the teacher and device screens against their goldens.
#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "core/model_io.h"
#include "tests/screens/screen_harness.h"
#include "ui/widget_plot.h"

namespace hst::test {
namespace {

namespace fs = std::filesystem;

// pixels within `tol` of an RGB colour inside rect
int CountNear(const cv::Mat& bgr, const cv::Rect& rect, ImU32 rgb, int tol) {
  const int r = static_cast<int>(rgb & 0xFF), g = static_cast<int>((rgb >> 8) & 0xFF),
            b = static_cast<int>((rgb >> 16) & 0xFF);
  int n = 0;
  const cv::Mat roi = bgr(rect & cv::Rect(0, 0, bgr.cols, bgr.rows));
  for (int y = 0; y < roi.rows; ++y)
    for (int x = 0; x < roi.cols; ++x) {
      const cv::Vec3b p = roi.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[0] - b) <= tol) ++n;
    }
  return n;
}

// pixels in the model's colours (the GMM's bluish green, the GMR tube's yellow, blended): green at
// least as strong as red, clearly more than blue; the orange demos and the grey box are not
int CountModelColoured(const cv::Mat& bgr, const cv::Rect& rect) {
  int n = 0;
  const cv::Mat roi = bgr(rect & cv::Rect(0, 0, bgr.cols, bgr.rows));
  for (int y = 0; y < roi.rows; ++y)
    for (int x = 0; x < roi.cols; ++x) {
      const cv::Vec3b p = roi.at<cv::Vec3b>(y, x);
      if (p[1] > 110 && p[1] + 10 >= p[2] && p[0] + 20 < p[1]) ++n;
    }
  return n;
}

class TeacherSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    workspace_ = new fs::path(fs::temp_directory_path() / ("hst_teacher_session_" + std::to_string(::getpid())));
    out_ = new fs::path(TestOutputDir() + "/teacher_session");
    fs::remove_all(*workspace_);
    fs::create_directories(*out_);
    app::HostOptions options;
    options.scale = 1.0f;
    options.initial.screen = ui::Screen::kTeacher;
    options.initial.workspace_dir = workspace_->string();
    options.initial.assets_dir = HST_ASSETS_DIR;
    options.initial.start_device = "sim:expert:pull-left-right-forward";
    host_ = new app::UiHost();
    std::string error;
    if (!host_->Open(options, &error)) throw std::runtime_error(error);
    host_->driver().Frames(3);
    const std::string& device_error = host_->app().state().device.error;
    if (device_error.find("not in this build") != std::string::npos) {
      skip_ = new std::string(device_error);
      return;
    }
    report_ = new ui::ScriptReport(
        host_->RunScript(ui::LoadScript(std::string(HST_TESTS_DIR) + "/scripts/teacher_session.txt"), out_->string()));
  }
  static void TearDownTestSuite() {
    delete skip_;
    delete report_;
    delete host_;
    std::error_code ec;
    fs::remove_all(*workspace_, ec);
    delete workspace_;
    delete out_;
  }
  static cv::Mat Shot(const std::string& name) { return cv::imread((*out_ / (name + ".png")).string(), cv::IMREAD_COLOR); }
  static cv::Mat ShowTeacher() {
    host_->driver().Click("nav.teacher");
    host_->driver().Settle();
    return ToBgr(host_->DriverScreenshot());
  }
  static RenderInfo Info() {
    const ui::FontReport& f = host_->fonts();
    return {host_->GlRenderer(), host_->GlVersion(), f.fallback ? "built-in" : f.path, f.digest};
  }

  static fs::path* workspace_;
  static fs::path* out_;
  static app::UiHost* host_;
  static ui::ScriptReport* report_;
  static std::string* skip_;  // why the session cannot run in this build
};

fs::path* TeacherSession::workspace_ = nullptr;
fs::path* TeacherSession::out_ = nullptr;
app::UiHost* TeacherSession::host_ = nullptr;
ui::ScriptReport* TeacherSession::report_ = nullptr;
std::string* TeacherSession::skip_ = nullptr;

// one test, because the session is the expensive part (ctest runs every test in its own process)
TEST_F(TeacherSession, RecordsFitsSavesAndShowsWhatAPersonWouldSee) {
  if (skip_) GTEST_SKIP() << "the device factory has no scripted expert yet: " << *skip_;
  ASSERT_EQ(report_->screenshots.size(), 3u);
  const ui::AppState& s = host_->app().state();
  {
    SCOPED_TRACE("three demos recorded, a model fitted and saved; the file reloads exactly");
    EXPECT_EQ(s.teacher.skill.demos.demo_count(), 3);
    ASSERT_TRUE(s.teacher.skill.model);
    EXPECT_GE(s.teacher.skill.model->K(), 3);
    EXPECT_LE(s.teacher.skill.model->K(), 7);
    const fs::path skill = *workspace_ / "skills" / "pull-left-right-forward-session";
    for (const char* f : {"demo_01.csv", "demo_02.csv", "demo_03.csv"})
      EXPECT_TRUE(fs::exists(skill / "demos" / f)) << f;
    const core::SkillModel loaded = core::LoadSkillModel((skill / "model.json").string());
    EXPECT_EQ(loaded.gmm.means, s.teacher.skill.model->gmm.means);
  }
  const cv::Mat device = Shot("device");
  ASSERT_FALSE(device.empty());
  {
    SCOPED_TRACE("the device screen against its golden");
    ComparePolicy policy;
    policy.masks = StandardMasks(host_->driver());
    EXPECT_TRUE(MatchesGolden("device", device, policy, Info()));
  }
  const cv::Mat teacher = ShowTeacher();
  const cv::Rect scene = RectOf(host_->driver().Item("teacher.scene"));
  {
    SCOPED_TRACE("the demo is drawn while it is recorded");
    const cv::Mat recording = Shot("teacher-recording");
    ASSERT_FALSE(recording.empty());
    // the live path in orange in the 3-D view; no model yet, so nothing in the model's colours
    // but the small axis triad
    EXPECT_GT(CountNear(recording, scene, ui::plot::palette::kOrange, 40), 60);
    EXPECT_LT(CountModelColoured(recording, scene), 100);
  }
  {
    SCOPED_TRACE("after the fit the tube and the BIC curve are on screen");
    EXPECT_GT(CountModelColoured(teacher, scene), 200) << "the GMM ellipsoids and the GMR tube";
    EXPECT_TRUE(host_->driver().Exists("teacher.bic.series.BIC"));
    EXPECT_TRUE(host_->driver().Item("teacher.bic.series.K*").visible);
    EXPECT_TRUE(host_->driver().Item("teacher.xyz.series.x").visible);
  }
  {
    SCOPED_TRACE("the teacher screen against its golden");
    ComparePolicy policy;
    policy.masks = StandardMasks(host_->driver());
    policy.masks.push_back({"teacher.summary.time", RectOf(host_->driver().Item("teacher.summary.time")), {}});
    policy.regions.push_back({"teacher.scene", scene, {28, 0.005, 1}});
    EXPECT_TRUE(MatchesGolden("teacher", teacher, policy, Info()));
  }
}

}  // namespace
}  // namespace hst::test
