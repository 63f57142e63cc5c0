#include "ui/scene_camera.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace hst::ui {

OrbitCamera FrameBox(const Eigen::Vector3f& min_D_m, const Eigen::Vector3f& max_D_m) {
  OrbitCamera c;
  c.target_D_m = 0.5f * (min_D_m + max_D_m);
  // the bounding sphere fits the vertical field of view (a box's corners never all point at the viewer
  // at once, so this leaves a margin)
  const float radius = std::max(0.5f * (max_D_m - min_D_m).norm(), 1e-3f);
  c.distance_m = 1.0f * radius / std::sin(0.5f * c.fov_y_rad);
  c.yaw_rad = 0.45f;    // a little to the user's right
  c.pitch_rad = 0.42f;  // and above
  c.min_distance_m = 0.2f * radius;
  c.max_distance_m = 20.0f * radius;
  return c;
}

Eigen::Vector3f EyePosition(const OrbitCamera& c) {
  const float cp = std::cos(c.pitch_rad);
  return c.target_D_m + c.distance_m * Eigen::Vector3f(cp * std::cos(c.yaw_rad),
                                                       cp * std::sin(c.yaw_rad),
                                                       std::sin(c.pitch_rad));
}

Eigen::Matrix4f ViewMatrix(const OrbitCamera& c) {
  const Eigen::Vector3f eye = EyePosition(c);
  const Eigen::Vector3f forward = (c.target_D_m - eye).normalized();
  // z is up; the pitch limit keeps forward away from it
  const Eigen::Vector3f right = forward.cross(Eigen::Vector3f::UnitZ()).normalized();
  const Eigen::Vector3f up = right.cross(forward);
  Eigen::Matrix4f v = Eigen::Matrix4f::Identity();
  v.block<1, 3>(0, 0) = right.transpose();
  v.block<1, 3>(1, 0) = up.transpose();
  v.block<1, 3>(2, 0) = -forward.transpose();
  v(0, 3) = -right.dot(eye);
  v(1, 3) = -up.dot(eye);
  v(2, 3) = forward.dot(eye);
  return v;
}

Eigen::Matrix4f ProjectionMatrix(const OrbitCamera& c, float aspect) {
  const float n = 0.05f * c.distance_m, f = 20.0f * c.distance_m;
  const float t = 1.0f / std::tan(0.5f * c.fov_y_rad);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = t / std::max(aspect, 1e-6f);
  p(1, 1) = t;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2.0f * f * n / (n - f);
  p(3, 2) = -1.0f;
  return p;
}

void Orbit(OrbitCamera* c, float dx_px, float dy_px, float rad_per_px) {
  c->yaw_rad -= dx_px * rad_per_px;
  c->pitch_rad = std::clamp(c->pitch_rad + dy_px * rad_per_px, -kMaxPitchRad, kMaxPitchRad);
  // keep the yaw in (-pi, pi] so long drags do not lose precision
  c->yaw_rad = std::remainder(c->yaw_rad, 6.28318530717958647692f);
}

void Zoom(OrbitCamera* c, float wheel_steps) {
  c->distance_m = std::clamp(c->distance_m * std::pow(0.9f, wheel_steps), c->min_distance_m,
                             c->max_distance_m);
}

bool ProjectToPixel(const OrbitCamera& c, const Eigen::Vector3f& p_D_m, float width_px,
                    float height_px, Eigen::Vector2f* pixel) {
  const Eigen::Vector4f clip =
      ProjectionMatrix(c, width_px / height_px) * ViewMatrix(c) * p_D_m.homogeneous();
  if (clip.w() <= 0) return false;
  const Eigen::Vector2f ndc = clip.head<2>() / clip.w();
  *pixel = Eigen::Vector2f((ndc.x() + 1) * 0.5f * width_px, (1 - ndc.y()) * 0.5f * height_px);
  return true;
}

}  // namespace hst::ui
