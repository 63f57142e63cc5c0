#include "ui/teacher_scene.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/gmr.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

// indices of x, y, z in the model's features, false when one is missing
bool SpatialColumns(const core::SkillModel& model, int cols[3]) {
  static const char* kNames[] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    const auto it = std::find(model.features.begin(), model.features.end(), kNames[c]);
    if (it == model.features.end() || it == model.features.begin()) return false;
    cols[c] = static_cast<int>(it - model.features.begin());
  }
  return true;
}

Rgba Color(ImU32 c, float alpha) {
  const ImVec4 v = ImGui::ColorConvertU32ToFloat4(c);
  return {v.x, v.y, v.z, alpha};
}

// every `stride`-th sample of a demo (and its last) as a polyline
ScenePolyline DemoLine(const core::Demonstration& demo, int stride, Rgba color, float width) {
  ScenePolyline line;
  const int T = demo.samples();
  for (int i = 0; i < T; i += stride) line.points_D_m.push_back(demo.values.row(i).head<3>().transpose());
  if (T > 0 && (T - 1) % stride != 0) line.points_D_m.push_back(demo.values.row(T - 1).head<3>().transpose());
  line.color = color;
  line.width_px = width;
  return line;
}

}  // namespace

bool SpatialComponent(const core::SkillModel& model, int k, Eigen::Vector3d* mean_D_m, Eigen::Matrix3d* cov_m2) {
  int cols[3];
  if (!SpatialColumns(model, cols)) return false;
  for (int a = 0; a < 3; ++a) {
    (*mean_D_m)(a) = model.gmm.means(k, cols[a]);
    for (int b = 0; b < 3; ++b) (*cov_m2)(a, b) = model.gmm.covariances[k](cols[a], cols[b]);
  }
  return true;
}

ReproductionView ReproduceSkill(const core::SkillModel& model, int samples) {
  int cols[3];
  if (!SpatialColumns(model, cols)) throw core::InputError("the model has no x, y, z features to reproduce");
  double lo = 0.0, hi = 1.0;
  if (model.input_range) {
    lo = model.input_range->min;
    hi = model.input_range->max;
  } else {
    lo = model.gmm.means.col(0).minCoeff();
    hi = model.gmm.means.col(0).maxCoeff();
  }
  if (!(hi > lo)) hi = lo + 1.0;
  core::GmrOptions options;
  options.inputs = {0};
  options.outputs = {cols[0], cols[1], cols[2]};
  const core::GaussianMixtureRegression gmr(model.gmm, options);
  ReproductionView view;
  view.t_s = Eigen::VectorXd::LinSpaced(std::max(2, samples), lo, hi);
  const core::GmrResult result = gmr.Reproduce(view.t_s);
  view.mean_D_m = result.means;
  view.covariance_m2.reserve(result.covariances.size());
  for (const Eigen::MatrixXd& c : result.covariances) view.covariance_m2.push_back(c);
  return view;
}

SceneDescription TeacherScene(const AppState& s) {
  SceneDescription scene;
  const DeviceView& d = s.device;
  const TeacherState& t = s.teacher;
  scene.boxes.push_back({d.workspace_min_D_m, d.workspace_max_D_m, {0.55f, 0.57f, 0.62f, 1.0f}});
  // demonstrations at about 100 Hz; the selected one brighter and thicker
  for (int m = 0; m < t.skill.demos.demo_count(); ++m) {
    const bool selected = m == t.selected_demo;
    const core::Demonstration& demo = t.skill.demos.demos[m];
    const int stride = std::max(1, demo.samples() / 600);
    scene.polylines.push_back(DemoLine(demo, stride, Color(plot::RoleColor(plot::Role::kTeacher), 1.0f),
                                       selected ? 3.0f : 1.0f));
    if (selected) scene.polylines.back().color = Color(plot::palette::kOrange, 1.0f);
  }
  // the demonstration being recorded, as it happens
  if (d.live_path_D_m.size() >= 2)
    scene.polylines.push_back({d.live_path_D_m, Color(plot::palette::kOrange, 1.0f), 2.5f});
  if (t.skill.model) {
    const Rgba model = Color(plot::RoleColor(plot::Role::kModel), 1.0f);
    for (int k = 0; k < t.skill.model->K(); ++k) {
      Eigen::Vector3d mean;
      Eigen::Matrix3d cov;
      if (!SpatialComponent(*t.skill.model, k, &mean, &cov)) break;
      scene.ellipsoids.push_back({mean, cov, 1.0, {model.r, model.g, model.b, 0.55f}});
      scene.ellipsoids.push_back({mean, cov, 2.0, {model.r, model.g, model.b, 0.15f}});
    }
  }
  if (!t.reproduction.empty()) {
    SceneTube tube;
    for (Eigen::Index i = 0; i < t.reproduction.mean_D_m.rows(); ++i)
      tube.mean_D_m.push_back(t.reproduction.mean_D_m.row(i).transpose());
    tube.covariance_m2 = t.reproduction.covariance_m2;
    tube.k_sigma = 2.0;
    tube.color = Color(plot::palette::kYellow, 0.22f);
    tube.mean_color = Color(plot::palette::kYellow, 1.0f);
    scene.tubes.push_back(std::move(tube));
  }
  if (d.connected) {
    scene.spheres.push_back({d.p_D_m, 0.0035, Color(d.recording ? plot::palette::kVermillion : plot::palette::kSkyBlue, 1.0f)});
    if (d.f_D_N.norm() > 1e-3) scene.arrows.push_back(ForceArrow(d.p_D_m, d.f_D_N, 0.008, {0.95f, 0.95f, 0.95f, 1.0f}));
  }
  return scene;
}

}  // namespace hst::ui
