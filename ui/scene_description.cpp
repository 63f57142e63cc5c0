#include "ui/scene_description.h"

#include <limits>

namespace hst::ui {

SceneArrow ForceArrow(const Eigen::Vector3d& p_D_m, const Eigen::Vector3d& f_D_N, double m_per_N,
                      Rgba color) {
  return SceneArrow{p_D_m, f_D_N * m_per_N, color};
}

void SceneBounds(const SceneDescription& scene, Eigen::Vector3d* min_D_m, Eigen::Vector3d* max_D_m) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(inf), hi = Eigen::Vector3d::Constant(-inf);
  const auto add = [&](const Eigen::Vector3d& p) {
    if (!p.allFinite()) return;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const SceneBox& b : scene.boxes) {
    add(b.min_D_m);
    add(b.max_D_m);
  }
  // a workspace box frames the view on its own: data inside it should not move the camera
  if (scene.boxes.empty()) {
    for (const ScenePolyline& l : scene.polylines)
      for (const Eigen::Vector3d& p : l.points_D_m) add(p);
    for (const SceneEllipsoid& e : scene.ellipsoids) add(e.mean_D_m);
    for (const SceneTube& t : scene.tubes)
      for (const Eigen::Vector3d& p : t.mean_D_m) add(p);
    for (const SceneSphere& s : scene.spheres) add(s.center_D_m);
  }
  if (!(lo.array() <= hi.array()).all()) {
    lo = Eigen::Vector3d::Constant(-0.05);
    hi = Eigen::Vector3d::Constant(0.05);
  }
  *min_D_m = lo;
  *max_D_m = hi;
}

}  // namespace hst::ui
