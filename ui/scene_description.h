// What the 3-D view shows, as plain data: boxes, polylines, ellipsoids, tubes, spheres and arrows
// in the device frame D (CHAI3D: x toward the user, y to the right, z up; metres). Screens fill
// one of these from the app state each frame; the renderer (ui/scene_renderer.h) turns it into
// pixels and nothing else reads it back.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hst::ui {

// clang-format off
struct Rgba {
  float r = 1, g = 1, b = 1, a = 1;          // linear 0..1, a = opacity
};

struct SceneBox {                            // wire box, e.g. the Falcon workspace
  Eigen::Vector3d min_D_m = Eigen::Vector3d::Constant(-0.05);
  Eigen::Vector3d max_D_m = Eigen::Vector3d::Constant(0.05);
  Rgba color;
};

struct ScenePolyline {                       // a demonstration, the trainee attempt, a reproduction
  std::vector<Eigen::Vector3d> points_D_m;   // vertices in order                       (N)
  Rgba color;
  float width_px = 2.0f;                     // line width in framebuffer pixels
};

struct SceneEllipsoid {                      // one GMM component's k-sigma surface
  Eigen::Vector3d mean_D_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Identity() * 1e-4;  // symmetric PSD, m^2
  double k_sigma = 1.0;                      // 1 = 1 sigma surface, 2 = 2 sigma
  Rgba color;                                // a < 1 draws it translucent, after opaque geometry
};

struct SceneTube {                           // the GMR mean with its uncertainty tube
  std::vector<Eigen::Vector3d> mean_D_m;     // expected position per step               (T)
  std::vector<Eigen::Matrix3d> covariance_m2;  // expected covariance per step, m^2        (T)
  double k_sigma = 2.0;                      // tube radius in standard deviations
  Rgba color;                                // tube surface colour (translucent when a < 1)
  Rgba mean_color;                           // the mean line drawn inside the tube
};

struct SceneSphere {                         // the live grip position
  Eigen::Vector3d center_D_m = Eigen::Vector3d::Zero();
  double radius_m = 0.003;
  Rgba color;
};

struct SceneArrow {                          // the force on the grip, scaled to a length
  Eigen::Vector3d origin_D_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vector_D_m = Eigen::Vector3d::Zero();  // tail to tip, metres on screen
  Rgba color;
};

struct SceneDescription {
  std::vector<SceneBox> boxes;
  std::vector<ScenePolyline> polylines;
  std::vector<SceneEllipsoid> ellipsoids;
  std::vector<SceneTube> tubes;
  std::vector<SceneSphere> spheres;
  std::vector<SceneArrow> arrows;
  bool show_axes = true;                     // a small x/y/z triad at the origin
  Rgba background{0.11f, 0.12f, 0.14f, 1.0f};
};
// clang-format on

// the arrow of a force f_D_N applied at p_D_m, drawn m_per_N metres long per newton
SceneArrow ForceArrow(const Eigen::Vector3d& p_D_m, const Eigen::Vector3d& f_D_N, double m_per_N,
                      Rgba color);

// the axis-aligned box around everything in the scene (the workspace boxes first), used to frame
// the camera; a 10 cm cube around the origin when the scene is empty
void SceneBounds(const SceneDescription& scene, Eigen::Vector3d* min_D_m, Eigen::Vector3d* max_D_m);

}  // namespace hst::ui
