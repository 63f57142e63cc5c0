#include "ui/scene_camera.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace hst::ui {
namespace {

TEST(OrbitCamera, EyeSitsAtTheDistanceFromTheTarget) {
  OrbitCamera c;
  c.target_D_m = {0.01f, -0.02f, 0.03f};
  c.distance_m = 0.4f;
  c.yaw_rad = 0.7f;
  c.pitch_rad = -0.3f;
  EXPECT_NEAR((EyePosition(c) - c.target_D_m).norm(), 0.4f, 1e-6f);
  // yaw 0, pitch 0: on +x, the user's side
  c.yaw_rad = c.pitch_rad = 0;
  EXPECT_TRUE(EyePosition(c).isApprox(c.target_D_m + Eigen::Vector3f(0.4f, 0, 0), 1e-6f));
}

TEST(OrbitCamera, ViewMatrixPutsTheTargetStraightAheadWithZUp) {
  OrbitCamera c;
  c.distance_m = 0.5f;
  c.yaw_rad = 0.0f;
  c.pitch_rad = 0.0f;
  const Eigen::Matrix4f v = ViewMatrix(c);
  const Eigen::Vector4f target = v * Eigen::Vector4f(0, 0, 0, 1);
  EXPECT_NEAR(target.x(), 0, 1e-6f);
  EXPECT_NEAR(target.y(), 0, 1e-6f);
  EXPECT_NEAR(target.z(), -0.5f, 1e-6f);
  // seen from the user's side, +y (the user's right) is to the right and +z up
  EXPECT_GT((v * Eigen::Vector4f(0, 0.1f, 0, 1)).x(), 0);
  EXPECT_GT((v * Eigen::Vector4f(0, 0, 0.1f, 1)).y(), 0);
  // a rigid transform: rotation part orthonormal
  const Eigen::Matrix3f r = v.block<3, 3>(0, 0);
  EXPECT_TRUE((r * r.transpose()).isIdentity(1e-5f));
}

TEST(OrbitCamera, ProjectionMapsTheTargetToTheViewportCentre) {
  const OrbitCamera c = FrameBox({-0.05f, -0.05f, -0.05f}, {0.05f, 0.05f, 0.05f});
  Eigen::Vector2f px;
  ASSERT_TRUE(ProjectToPixel(c, c.target_D_m, 640, 480, &px));
  EXPECT_NEAR(px.x(), 320, 1e-3f);
  EXPECT_NEAR(px.y(), 240, 1e-3f);
  // every corner of the framed box is inside the viewport
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f corner((i & 1) ? 0.05f : -0.05f, (i & 2) ? 0.05f : -0.05f, (i & 4) ? 0.05f : -0.05f);
    ASSERT_TRUE(ProjectToPixel(c, corner, 640, 480, &px));
    EXPECT_GT(px.x(), 0);
    EXPECT_LT(px.x(), 640);
    EXPECT_GT(px.y(), 0);
    EXPECT_LT(px.y(), 480);
  }
  // a point behind the eye is reported as such
  const Eigen::Vector3f behind = EyePosition(c) + (EyePosition(c) - c.target_D_m);
  EXPECT_FALSE(ProjectToPixel(c, behind, 640, 480, &px));
}

TEST(OrbitCamera, DepthIsMinusOneAtNearAndOneAtFar) {
  OrbitCamera c;
  c.distance_m = 1.0f;
  const Eigen::Matrix4f p = ProjectionMatrix(c, 1.5f);
  const auto ndc_z = [&](float z_cam) {
    const Eigen::Vector4f clip = p * Eigen::Vector4f(0, 0, z_cam, 1);
    return clip.z() / clip.w();
  };
  EXPECT_NEAR(ndc_z(-0.05f), -1.0f, 1e-4f);
  EXPECT_NEAR(ndc_z(-20.0f), 1.0f, 1e-4f);
  EXPECT_LT(ndc_z(-1.0f), ndc_z(-2.0f));  // further is deeper
}

TEST(OrbitCamera, DraggingRightTurnsTheSceneWithTheMouse) {
  OrbitCamera c;
  c.distance_m = 1.0f;
  // a point on the user's right (+y) seen from yaw 0 is right of centre; after dragging right the
  // eye moves left around the target (yaw decreases) and that point comes toward the viewer
  Orbit(&c, 100, 0);
  EXPECT_NEAR(c.yaw_rad, -1.0f, 1e-6f);
  Orbit(&c, 0, -1e6f);
  EXPECT_FLOAT_EQ(c.pitch_rad, -kMaxPitchRad);
  Orbit(&c, 0, 1e6f);
  EXPECT_FLOAT_EQ(c.pitch_rad, kMaxPitchRad);
  // still a valid view at the pitch limit
  EXPECT_TRUE(ViewMatrix(c).allFinite());
  // yaw wraps instead of growing without bound
  for (int i = 0; i < 100; ++i) Orbit(&c, 1000, 0);
  EXPECT_LE(std::abs(c.yaw_rad), 3.1416f);
}

TEST(OrbitCamera, ZoomIsMultiplicativeAndClamped) {
  OrbitCamera c;
  c.distance_m = 1.0f;
  c.min_distance_m = 0.5f;
  c.max_distance_m = 2.0f;
  Zoom(&c, 1);
  EXPECT_NEAR(c.distance_m, 0.9f, 1e-6f);
  Zoom(&c, -1);
  EXPECT_NEAR(c.distance_m, 1.0f, 1e-6f);
  Zoom(&c, 100);
  EXPECT_FLOAT_EQ(c.distance_m, 0.5f);
  Zoom(&c, -100);
  EXPECT_FLOAT_EQ(c.distance_m, 2.0f);
}

}  // namespace
}  // namespace hst::ui
