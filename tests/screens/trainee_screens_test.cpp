// Trainee mode off-screen: the scripted trainee session (tests/scripts/trainee_session.txt) on
// the simulated Falcon with a simulated novice, then what a person would see: while the
// eyes-closed trials run, the view is a dark, even panel with the notice and nothing of the
// target's colour; after the eyes-open session the target, the attempt on it, the scores and the
// history; both screens against their goldens.
#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "core/trainee_store.h"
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

// the target path's colour (the GMR mean and tube in yellow, blended on the dark background):
// red and green both strong and close, blue far below them
int CountTargetColoured(const cv::Mat& bgr, const cv::Rect& rect) {
  int n = 0;
  const cv::Mat roi = bgr(rect & cv::Rect(0, 0, bgr.cols, bgr.rows));
  for (int y = 0; y < roi.rows; ++y)
    for (int x = 0; x < roi.cols; ++x) {
      const cv::Vec3b p = roi.at<cv::Vec3b>(y, x);
      if (p[2] > 90 && p[1] > 85 && std::abs(p[2] - p[1]) < 40 && p[0] + 50 < p[1]) ++n;
    }
  return n;
}

class TraineeSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    workspace_ = new fs::path(fs::temp_directory_path() / ("hst_trainee_session_" + std::to_string(::getpid())));
    out_ = new fs::path(TestOutputDir() + "/trainee_session");
    fs::remove_all(*workspace_);
    fs::create_directories(*out_);
    app::HostOptions options;
    options.scale = 1.0f;
    options.initial.screen = ui::Screen::kTrainee;
    options.initial.workspace_dir = workspace_->string();
    options.initial.assets_dir = HST_ASSETS_DIR;
    options.initial.start_device = "sim:novice:average";
    host_ = new app::UiHost();
    std::string error;
    if (!host_->Open(options, &error)) throw std::runtime_error(error);
    host_->driver().Frames(3);
    report_ = new ui::ScriptReport(
        host_->RunScript(ui::LoadScript(std::string(HST_TESTS_DIR) + "/scripts/trainee_session.txt"), out_->string()));
  }
  static void TearDownTestSuite() {
    delete report_;
    delete host_;
    std::error_code ec;
    fs::remove_all(*workspace_, ec);
    delete workspace_;
    delete out_;
  }
  static cv::Mat Shot(const std::string& name) { return cv::imread((*out_ / (name + ".png")).string(), cv::IMREAD_COLOR); }
  static RenderInfo Info() {
    const ui::FontReport& f = host_->fonts();
    return {host_->GlRenderer(), host_->GlVersion(), f.fallback ? "built-in" : f.path, f.digest};
  }
  static std::vector<Region> Masks() {
    std::vector<Region> masks = StandardMasks(host_->driver());
    // the skill's file lives in a per-run temporary workspace
    masks.push_back({"trainee.skill_source", RectOf(host_->driver().Item("trainee.skill_source")), {}});
    return masks;
  }

  static fs::path* workspace_;
  static fs::path* out_;
  static app::UiHost* host_;
  static ui::ScriptReport* report_;
};

fs::path* TraineeSession::workspace_ = nullptr;
fs::path* TraineeSession::out_ = nullptr;
app::UiHost* TraineeSession::host_ = nullptr;
ui::ScriptReport* TraineeSession::report_ = nullptr;

// one test, because the session is the expensive part (ctest runs every test in its own process)
TEST_F(TraineeSession, BlanksTheViewEyesClosedAndShowsScoresAndHistoryEyesOpen) {
  ASSERT_EQ(report_->screenshots.size(), 2u);
  const ui::AppState& s = host_->app().state();
  {
    SCOPED_TRACE("an eyes-closed session of one trial and an eyes-open one of two, stored in the workspace");
    EXPECT_EQ(s.trainee.history.history.rows.size(), 3u);
    ASSERT_EQ(s.trainee.history.comparisons.size(), 1u);
    const core::TraineeStore store(workspace_->string());
    const std::vector<core::SessionSummary> sessions = store.ListSessions("ann");
    ASSERT_EQ(sessions.size(), 2u);
    EXPECT_EQ(sessions[0].plan.condition, core::SessionCondition::kEyesClosed);
    EXPECT_EQ(sessions[0].trials_done, 1);
    EXPECT_EQ(sessions[1].trials_done, 2);
    for (const core::SessionSummary& summary : sessions) EXPECT_TRUE(summary.complete);
  }
  const cv::Mat open = Shot("trainee");
  const cv::Mat closed = Shot("trainee-eyes-closed");
  ASSERT_FALSE(open.empty());
  ASSERT_FALSE(closed.empty());
  // the eyes-closed notice takes the 3-D view's place: one rectangle for both screenshots
  const cv::Rect view = RectOf(host_->driver().Item("trainee.scene"));
  ASSERT_GT(view.area(), 100 * 100);
  {
    SCOPED_TRACE("eyes closed: the view is a dark even panel with the notice, nothing of the target");
    EXPECT_EQ(CountTargetColoured(closed, view), 0) << "no target path behind the notice";
    EXPECT_EQ(CountNear(closed, view, ui::plot::palette::kSkyBlue, 30), 0) << "no grip";
    EXPECT_EQ(CountNear(closed, view, ui::plot::palette::kVermillion, 30), 0) << "no attempt";
    cv::Mat grey;
    cv::cvtColor(closed(view), grey, cv::COLOR_BGR2GRAY);
    const int dark = cv::countNonZero(grey < 8);
    EXPECT_GT(dark, view.area() * 85 / 100) << "mostly black";
    const int bright = cv::countNonZero(grey > 200);
    EXPECT_GT(bright, 400) << "the large notice and the cue are legible";
    // the notice's band (upper part) holds white text and nothing else
    const cv::Rect band(view.x, view.y + view.height / 6, view.width, view.height / 6);
    cv::Mat band_grey;
    cv::cvtColor(closed(band), band_grey, cv::COLOR_BGR2GRAY);
    EXPECT_GT(cv::countNonZero(band_grey > 200), 300) << "EYES CLOSED";
    EXPECT_GT(CountNear(closed, view, ui::plot::palette::kBluishGreen, 40), 100) << "the GO cue";
  }
  {
    SCOPED_TRACE("eyes open: the target, the attempt on it, the scores and the history");
    EXPECT_GT(CountTargetColoured(open, view), 300) << "the GMR mean and tube";
    EXPECT_GT(CountNear(open, view, ui::plot::palette::kVermillion, 40), 100) << "the attempt overlaid";
    EXPECT_TRUE(host_->driver().Item("trainee.score.2").visible);
    EXPECT_TRUE(host_->driver().Item("trainee.history.training.series.eyes-open").visible);
    EXPECT_TRUE(host_->driver().Exists("trainee.history.training.series.eyes-closed"));
    EXPECT_TRUE(host_->driver().Exists("trainee.compare.training"));
  }
  {
    SCOPED_TRACE("the history charts exported as PNG with the app's GL context");
    host_->driver().Click("trainee.export_png");
    const fs::path png = *workspace_ / "trainees" / "ann" / "history-lift-push-lower-return.png";
    ASSERT_EQ(s.trainee.history.exported_png, png.string()) << s.status.text;
    const cv::Mat chart = cv::imread(png.string(), cv::IMREAD_COLOR);
    ASSERT_EQ(chart.cols, 1000);
    ASSERT_EQ(chart.rows, 900);
    // the training panel (top half) holds both conditions' points, the expected line in yellow
    const cv::Rect top(0, 0, chart.cols, chart.rows / 2);
    EXPECT_GT(CountNear(chart, top, ui::plot::palette::kSkyBlue, 30), 30) << "eyes-open";
    EXPECT_GT(CountNear(chart, top, ui::plot::palette::kReddishPurple, 30), 10) << "eyes-closed";
    EXPECT_GT(CountNear(chart, top, ui::plot::palette::kYellow, 30), 30) << "expected likelihood";
    host_->driver().MoveAway();
  }
  {
    SCOPED_TRACE("both screens against their goldens");
    ComparePolicy policy;
    policy.masks = Masks();
    policy.regions.push_back({"trainee.scene", view, {28, 0.005, 1}});
    EXPECT_TRUE(MatchesGolden("trainee", open, policy, Info()));
    ComparePolicy closed_policy;
    closed_policy.masks = Masks();
    EXPECT_TRUE(MatchesGolden("trainee-eyes-closed", closed, closed_policy, Info()));
  }
}

}  // namespace
}  // namespace hst::test
