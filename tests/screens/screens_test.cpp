// Screenshot tests of the real UI off-screen (OSMesa, llvmpipe): each screen against its golden
// with per-region tolerances, plus semantic probes that do not need a golden at all.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "tests/screens/screen_harness.h"
#include "ui/scene_camera.h"

namespace hst::test {
namespace {

// plots and chrome are 2-D ImGui drawing: strict everywhere
TEST(Screens, GalleryPlots) {
  ScreenHarness h("gallery");
  const cv::Mat image = h.Capture();
  ComparePolicy policy;
  policy.masks = h.StandardMasks();
  EXPECT_TRUE(MatchesGolden("gallery", image, policy, h.Info()));
}

// the 3-D viewport gets the looser, shift-tolerant policy; the chrome around it stays strict
TEST(Screens, GalleryScene) {
  ScreenHarness h("gallery-scene");
  const cv::Mat image = h.Capture();
  ComparePolicy policy;
  policy.masks = h.StandardMasks();
  policy.regions.push_back({"gallery.scene", h.Rect("gallery.scene"), {28, 0.005, 1}});
  EXPECT_TRUE(MatchesGolden("gallery_scene", image, policy, h.Info()));
}

// a Drake-style probe: the grip sphere is drawn where the camera math says, in the trainee's
// vermillion, and the viewport's corner is the scene background
TEST(Screens, GripSphereIsWhereTheCameraProjectsIt) {
  ScreenHarness h("gallery-scene");
  const cv::Mat image = h.Capture();
  const cv::Rect view = h.Rect("gallery.scene");
  const ui::GalleryView& gallery = h.host().app().ui().gallery;
  const ui::SceneDescription scene = ui::GalleryScene(gallery.data, h.host().app().state().gallery);
  ASSERT_EQ(scene.spheres.size(), 1u);
  Eigen::Vector2f px;
  ASSERT_TRUE(ui::ProjectToPixel(gallery.scene.camera, scene.spheres[0].center_D_m.cast<float>(),
                                 static_cast<float>(view.width), static_cast<float>(view.height), &px));
  const cv::Vec3b grip = image.at<cv::Vec3b>(view.y + static_cast<int>(px.y()), view.x + static_cast<int>(px.x()));
  // BGR: strongly red, some green, little blue (lit vermillion, maybe under a translucent tube)
  EXPECT_GT(grip[2], 140) << grip;
  EXPECT_GT(grip[2], grip[1] + 50) << grip;
  EXPECT_LT(grip[0], 90) << grip;
  const cv::Vec3b corner = image.at<cv::Vec3b>(view.y + 6, view.x + 6);
  const ui::Rgba bg = scene.background;
  EXPECT_NEAR(corner[2], bg.r * 255, 2.5);
  EXPECT_NEAR(corner[1], bg.g * 255, 2.5);
  EXPECT_NEAR(corner[0], bg.b * 255, 2.5);
}

// the same scripted session twice gives the same bytes (fixed dt, no wall clock on screen)
TEST(Screens, RenderingIsDeterministic) {
  cv::Mat first, second;
  for (cv::Mat* out : {&first, &second}) {
    ScreenHarness h("gallery-scene", 480, 320);
    h.driver().Drag("gallery.scene", ImVec2(40, 10));
    *out = h.Capture();
    cv::rectangle(*out, h.Rect("status.frame_time"), cv::Scalar::all(0), cv::FILLED);
  }
  cv::Mat diff;
  cv::absdiff(first, second, diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);
}

}  // namespace
}  // namespace hst::test
