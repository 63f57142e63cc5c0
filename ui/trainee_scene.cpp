#include "ui/trainee_scene.h"

#include <imgui.h>

#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

Rgba Color(ImU32 c, float alpha) {
  const ImVec4 v = ImGui::ColorConvertU32ToFloat4(c);
  return {v.x, v.y, v.z, alpha};
}

}  // namespace

SceneDescription TraineeScene(const AppState& s, int attempt) {
  SceneDescription scene;
  const TraineeState& t = s.trainee;
  // the trainee relies on the hand alone: nothing of the path or the grip reaches the screen
  if (EyesClosedBlanking(t)) {
    scene.show_axes = false;
    scene.background = {0.0f, 0.0f, 0.0f, 1.0f};
    return scene;
  }
  const DeviceView& d = s.device;
  // no workspace box: the camera frames the target and the attempt, so their differences show
  if (!t.skill.reproduction.empty()) {
    SceneTube tube;
    for (Eigen::Index i = 0; i < t.skill.reproduction.mean_D_m.rows(); ++i)
      tube.mean_D_m.push_back(t.skill.reproduction.mean_D_m.row(i).transpose());
    tube.covariance_m2 = t.skill.reproduction.covariance_m2;
    tube.k_sigma = 2.0;
    tube.color = Color(plot::palette::kYellow, 0.22f);
    tube.mean_color = Color(plot::palette::kYellow, 1.0f);
    scene.tubes.push_back(std::move(tube));
  }
  const SessionRunView& run = t.run;
  const bool running = run.stage == RunStage::kRunning;
  // the attempt on the target: the chosen finished trial, or the latest one
  const int n = static_cast<int>(run.results.size());
  const int shown = attempt >= 0 && attempt < n ? attempt : n - 1;
  if (shown >= 0 && !(running && run.live_path_D_m.size() >= 2)) {
    const core::Demonstration& traj = run.results[shown].trajectory;
    ScenePolyline line;
    for (int i = 0; i < traj.samples(); ++i) line.points_D_m.push_back(traj.values.row(i).head<3>().transpose());
    line.color = Color(plot::RoleColor(plot::Role::kTrainee), 1.0f);
    line.width_px = 3.0f;
    if (line.points_D_m.size() >= 2) scene.polylines.push_back(std::move(line));
  }
  if (running) {
    if (run.live_path_D_m.size() >= 2)
      scene.polylines.push_back({run.live_path_D_m, Color(plot::RoleColor(plot::Role::kTrainee), 1.0f), 2.5f});
    scene.spheres.push_back({run.p_D_m, 0.0035, Color(plot::palette::kSkyBlue, 1.0f)});
  } else if (d.connected) {
    scene.spheres.push_back({d.p_D_m, 0.0035, Color(plot::palette::kSkyBlue, 1.0f)});
  }
  return scene;
}

}  // namespace hst::ui
