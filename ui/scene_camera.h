// The orbit camera of the 3-D view: pure math (no GL, no ImGui), unit-tested in
// tests/ui/scene_camera_test.cpp. The camera circles a target point in the device frame D with z up.
#pragma once

#include <Eigen/Core>

namespace hst::ui {

// clang-format off
struct OrbitCamera {
  Eigen::Vector3f target_D_m = Eigen::Vector3f::Zero();  // point looked at and orbited
  float distance_m = 0.3f;                   // eye to target
  float yaw_rad = 0.0f;                      // about +z; 0 puts the eye on +x, the user's side
  float pitch_rad = 0.0f;                    // elevation of the eye above the target's xy-plane
  float fov_y_rad = 0.7f;                    // vertical field of view
  float min_distance_m = 0.02f;              // zoom limits
  float max_distance_m = 5.0f;
};
// clang-format on

// limits of the pitch, so the view never flips over the pole
constexpr float kMaxPitchRad = 1.5f;  // ~86 degrees

// a camera looking at the centre of the box from the user's side, a little from the right and
// above, far enough that the whole box fits the vertical field of view
OrbitCamera FrameBox(const Eigen::Vector3f& min_D_m, const Eigen::Vector3f& max_D_m);

Eigen::Vector3f EyePosition(const OrbitCamera& c);
// world (device frame) to camera: right-handed, camera looks down -z, +y up on screen
Eigen::Matrix4f ViewMatrix(const OrbitCamera& c);
// OpenGL clip matrix (depth to [-1, 1]); near and far planes scale with the distance
Eigen::Matrix4f ProjectionMatrix(const OrbitCamera& c, float aspect);

// drag by (dx, dy) pixels: right moves the eye left around the target (the scene turns with the
// mouse), down raises it; rad_per_px radians per pixel
void Orbit(OrbitCamera* c, float dx_px, float dy_px, float rad_per_px = 0.01f);
// wheel steps (positive = toward the target), 10% per step, within the distance limits
void Zoom(OrbitCamera* c, float wheel_steps);

// where a point lands in a width x height viewport, pixels from the top-left; false when it is
// behind the eye
bool ProjectToPixel(const OrbitCamera& c, const Eigen::Vector3f& p_D_m, float width_px,
                    float height_px, Eigen::Vector2f* pixel);

}  // namespace hst::ui
