// The hand-spinning screen rendered off-screen with the real simulation behind it: the empty
// screen and a fitted one against goldens, and a catch checked by what a person would see (the
// disk-angle curve ends on the phi_d line, the drawn disk's pointer stands at phi_d).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "tests/screens/screen_harness.h"

namespace hst::test {
namespace {

// frames until the panel's job has finished (the simulation runs on its own thread)
void WaitForSpinJob(ScreenHarness& h) {
  for (int i = 0; i < 12000 && h.host().app().state().spin.running; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    h.driver().Frames(1);
  }
  ASSERT_FALSE(h.host().app().state().spin.running) << "the spinning job did not finish";
  h.driver().Frames(2);
  ASSERT_EQ(h.host().app().state().spin.error, "");
}

// K fixed (no criterion sweep) keeps the fit to a few seconds
void UseFixedK(ScreenHarness& h, int K) { h.host().app().host_state().spin.settings.K = K; }

TEST(SpinScreen, EmptyScreenShowsTheControlsAndEmptyPlots) {
  ScreenHarness h("handspin");
  const cv::Mat image = h.Capture();
  ComparePolicy policy;
  policy.masks = h.StandardMasks();
  EXPECT_TRUE(MatchesGolden("handspin", image, policy, h.Info()));
}

TEST(SpinScreen, FittedProfilesAreDrawnWithTheirBandsOverTheDemonstrations) {
  ScreenHarness h("handspin");
  UseFixedK(h, 12);
  h.driver().Click("spin.fit");
  WaitForSpinJob(h);
  const ui::SpinState& st = h.host().app().state().spin;
  ASSERT_TRUE(st.session);
  ASSERT_EQ(st.session->profiles.size(), 3u);
  const cv::Mat image = h.Capture();
  // the four joint-angle channels are on screen, inside the plot
  const cv::Rect plot = h.Rect("spin.angles");
  for (const char* c : {"q11", "q12", "q21", "q22"}) {
    const cv::Rect series = h.Rect(std::string("spin.angles.series.") + c);
    EXPECT_GT(series.area(), 0) << c;
    EXPECT_EQ((series & plot), series) << c;
  }
  ComparePolicy policy;
  policy.masks = h.StandardMasks();
  EXPECT_TRUE(MatchesGolden("handspin_profiles", image, policy, h.Info()));
}

TEST(SpinScreen, ACatchAtPhiDEndsOnTheTargetLineAndTheDrawnDiskPointsThere) {
  ScreenHarness h("handspin");
  UseFixedK(h, 12);
  h.driver().Click("spin.catch");  // fits, learns T_a by ILC, then catches at 120 deg
  WaitForSpinJob(h);
  const ui::SpinState& st = h.host().app().state().spin;
  ASSERT_TRUE(st.trial);
  EXPECT_EQ(st.tab, ui::SpinTab::kTrial);
  const double final_deg = st.trial->outcome.final_deg;
  EXPECT_NEAR(final_deg, 120.0, 3.0);
  const cv::Mat image = h.Capture();

  // the curve's highest point is on the dashed phi_d line (within 3 deg of the plot's scale)
  const cv::Rect curve = h.Rect("spin.trial_plot.series.disk angle");
  const cv::Rect target = h.Rect("spin.trial_plot.series.φ_d");
  const double px_per_deg = curve.height / (st.trial->trace.disk_angle_rad.maxCoeff() * 180 / M_PI -
                                            st.trial->trace.disk_angle_rad.minCoeff() * 180 / M_PI);
  EXPECT_NEAR(curve.y, target.y + target.height / 2.0, 3.0 * px_per_deg + 2.0);

  // the pointer on the drawn disk: bluish green at phi_final clockwise from 12 o'clock
  const cv::Rect disk = h.Rect("spin.hand.disk");
  const double R = disk.width / 2.0, a = final_deg * M_PI / 180;
  const cv::Point2d c(disk.x + R, disk.y + R);
  const cv::Vec3b on = image.at<cv::Vec3b>(cvRound(c.y - 0.6 * R * std::cos(a)), cvRound(c.x + 0.6 * R * std::sin(a)));
  EXPECT_GT(on[1], 120) << on;  // BGR: green strong, red weak
  EXPECT_LT(on[2], 60) << on;
  // ... and not at 12 o'clock, where it started
  const cv::Vec3b start = image.at<cv::Vec3b>(cvRound(c.y - 0.6 * R), cvRound(c.x));
  EXPECT_LT(start[1], 120) << start;
}

}  // namespace
}  // namespace hst::test
