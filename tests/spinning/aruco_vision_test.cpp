#include "devices/spinning/aruco_vision.h"

#include <gtest/gtest.h>

#include <cmath>

#include "app/osmesa_context.h"
#include "devices/spinning/marker_texture.h"
#include "devices/spinning/spin_experiment.h"
#include "devices/spinning/spin_files.h"

namespace hst::spin {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(ArucoVision, RefusesToRenderWithoutAGlContext) {
  // each test runs in its own process under ctest, so no context is current here
  const SpinModel model;
  EXPECT_FALSE(HasCurrentGlContext());
  EXPECT_THROW(SceneRenderer{model}, std::runtime_error);
}

TEST(ArucoVision, TheCommittedMarkerTextureIsWhatTheGeneratorDraws) {
  const Image committed = ReadPng(std::string(HST_ASSETS_DIR) + "/spinning/aruco_4x4_50_id0.png");
  const Image drawn = MarkerTextureImage();
  EXPECT_EQ(committed.width, 160);
  EXPECT_EQ(committed.channels, 1);
  EXPECT_EQ(committed.pixels, drawn.pixels);
}

TEST(ArucoVision, TheDetectedAngleAgreesWithTheTrueAngle) {
  app::OsmesaContext gl;
  std::string error;
  ASSERT_TRUE(gl.Create(640, 480, &error)) << error;
  SpinModel model;
  const core::SpinParams params;
  SceneRenderer renderer(model);
  EXPECT_EQ(renderer.width(), 640);
  EXPECT_EQ(renderer.height(), 480);
  for (double deg : {0.0, 17.0, 44.5, 90.0, 133.0, -29.0, 179.0}) {
    model.Reset(core::HandJoints::Zero());
    model.PoseDiskForRendering(deg * kDeg);
    const auto det = DetectMarker(renderer.Render(model));
    ASSERT_TRUE(det.has_value()) << deg;
    double diff = det->angle_rad - deg * kDeg;
    diff -= 2 * M_PI * std::round(diff / (2 * M_PI));
    EXPECT_LT(std::abs(diff) / kDeg, 0.4) << "disk at " << deg << " deg";
    // the tag's centre is the disk's: the camera looks straight down on it
    EXPECT_NEAR(det->center_x_px, 320.0, 2.0);
  }
  // a uniform image has no tag
  Image blank;
  blank.width = 64;
  blank.height = 48;
  blank.channels = 3;
  blank.pixels.assign(64 * 48 * 3, 128);
  EXPECT_FALSE(DetectMarker(blank).has_value());
}

TEST(ArucoVision, ClosedLoopCatchWithRenderedVision) {
  app::OsmesaContext gl;
  std::string error;
  ASSERT_TRUE(gl.Create(640, 480, &error)) << error;
  SpinModel model;
  const core::SpinParams params;
  ArucoVision vision(model);
  const TrialResult r = RunCatch(model, params, ExpertMotionPlan(model, params), vision, 120.0, 0.12, 3);
  // every frame found the tag and measured the disk to a fraction of a degree
  ASSERT_GT(r.trace.frames.size(), 30u);
  double sq = 0.0;
  for (const core::VisionFrame& f : r.trace.frames) {
    ASSERT_TRUE(f.detected) << "frame at " << f.capture_time_s;
    const long i = std::lround(f.capture_time_s / 0.001);
    const double e = (f.angle_rad - r.trace.disk_angle_rad(i)) / kDeg;
    sq += e * e;
  }
  EXPECT_LT(std::sqrt(sq / r.trace.frames.size()), 0.3);
  EXPECT_LT(std::abs(r.outcome.error_deg), 3.0);
  EXPECT_EQ(vision.last_image().width, 640);
}

}  // namespace
}  // namespace hst::spin
