// The widget gallery: every custom widget with canned data, in two tabs.
//   Plots: x/y/z against time with demonstrations and the GMR +-2 sigma band; the path seen from
//          above with GMM 2-sigma ellipses (equal aspect); BIC against K with K* marked; attempt
//          scores as bars with the expected likelihood; force gauges and the controls that drive
//          the canned parameters (through intents, like every real panel).
//   3-D:   the workspace box, demonstrations, GMM 1/2-sigma ellipsoids, the GMR tube, a trainee
//          attempt, the grip and the force on it.
// One golden screenshot per tab covers the widget library (tests/screens/).
#include <imgui.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/covariance_shape.h"
#include "ui/panels.h"
#include "ui/test_hooks.h"
#include "ui/widget_gauge.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

constexpr double kMm = 1000.0;        // metres -> millimetres for display
constexpr double kLimit_N = 8.0;      // the Falcon's force ceiling (DeviceSpec default)
constexpr const char* kAxisNames[] = {"x", "y", "z"};

std::vector<double> Row(const Eigen::Matrix3Xd& m, int row, double scale) {
  std::vector<double> v(static_cast<size_t>(m.cols()));
  for (int i = 0; i < m.cols(); ++i) v[i] = m(row, i) * scale;
  return v;
}

Rgba FromColor(ImU32 c, float alpha) {
  const ImVec4 v = ImGui::ColorConvertU32ToFloat4(c);
  return {v.x, v.y, v.z, alpha};
}

void XyzPlot(const GalleryData& d, const GalleryState& g, ImVec2 size) {
  if (!plot::Begin("##xyz", size, {.title = "Position against time", .x = {.label = "time (s)", .pad = 0.0},
                                   .y = {.label = "position (mm)"}, .automation_name = "gallery.xyz"}))
    return;
  const int n = static_cast<int>(d.t_s.size());
  for (int c = 0; c < 3; ++c) {
    const ImU32 color = plot::AutoColor(c);
    for (const Eigen::Matrix3Xd& demo : d.demos_m) {
      const std::vector<double> v = Row(demo, c, kMm);
      plot::Line((std::string("##demo ") + kAxisNames[c]).c_str(), d.t_s.data(), v.data(), n,
                 {.color = plot::WithAlpha(color, 0.35f), .thickness = 1.0f});
    }
    std::vector<double> mean = Row(d.gmr_mean_m, c, kMm), lo(n), hi(n);
    for (int i = 0; i < n; ++i) {
      const double s = 2.0 * std::sqrt(d.gmr_cov_m2[i](c, c)) * kMm;
      lo[i] = mean[i] - s;
      hi[i] = mean[i] + s;
    }
    if (g.show_band) plot::Band(kAxisNames[c], d.t_s.data(), lo.data(), hi.data(), n, {.color = color});
    plot::Line(kAxisNames[c], d.t_s.data(), mean.data(), n, {.color = color, .thickness = 2.0f});
  }
  plot::End();
}

void TopViewPlot(const GalleryData& d, ImVec2 size) {
  // seen from above: y (the user's right) across, x (toward the user) up the screen
  if (!plot::Begin("##top", size, {.title = "Path from above", .x = {.label = "y (mm)"}, .y = {.label = "x (mm)"},
                                   .equal_aspect = true, .automation_name = "gallery.top"}))
    return;
  const int n = static_cast<int>(d.t_s.size());
  for (const Eigen::Matrix3Xd& demo : d.demos_m) {
    const std::vector<double> x = Row(demo, 1, kMm), y = Row(demo, 0, kMm);
    plot::Line("demonstrations", x.data(), y.data(), n, {.role = plot::Role::kTeacher, .thickness = 1.0f});
  }
  std::vector<double> mx, my;
  for (int k = 0; k < d.gmm.K(); ++k) {
    const Eigen::Vector2d mean(d.gmm.means(k, 1), d.gmm.means(k, 0));
    const Eigen::Matrix2Xd e = core::EllipsePoints(mean * kMm, core::Marginal2(d.gmm.covariances[k], 1, 0) * kMm * kMm,
                                                   2.0, 48);
    std::vector<double> ex(static_cast<size_t>(e.cols())), ey(static_cast<size_t>(e.cols()));
    for (int i = 0; i < e.cols(); ++i) {
      ex[i] = e(0, i);
      ey[i] = e(1, i);
    }
    plot::Polygon("GMM 2σ", ex.data(), ey.data(), static_cast<int>(ex.size()),
                  {.role = plot::Role::kModel, .thickness = 1.0f});
    mx.push_back(mean.x() * kMm);
    my.push_back(mean.y() * kMm);
  }
  plot::Markers("GMM 2σ", mx.data(), my.data(), static_cast<int>(mx.size()), {.role = plot::Role::kModel, .size = 3.0f});
  const std::vector<double> gx = Row(d.gmr_mean_m, 1, kMm), gy = Row(d.gmr_mean_m, 0, kMm);
  plot::Line("GMR mean", gx.data(), gy.data(), n, {.color = plot::palette::kYellow, .thickness = 2.0f});
  const std::vector<double> ax = Row(d.attempt_m, 1, kMm), ay = Row(d.attempt_m, 0, kMm);
  plot::Line("attempt", ax.data(), ay.data(), n, {.role = plot::Role::kTrainee, .thickness = 1.5f});
  plot::End();
}

void BicPlot(const GalleryData& d, const GalleryState& g, ImVec2 size) {
  if (!plot::Begin("##bic", size, {.title = "Model selection", .x = {.label = "components K", .integer = true},
                                   .y = {.label = "BIC"}, .automation_name = "gallery.bic"}))
    return;
  const int n = static_cast<int>(d.bic_k.size());
  plot::Line("EM sweep", d.bic_k.data(), d.bic.data(), n);
  plot::Markers("EM sweep", d.bic_k.data(), d.bic.data(), n);
  plot::Line("incremental k-means", d.bic_k.data(), d.bic_incremental.data(), n);
  const int k = std::clamp(g.chosen_k, 1, n);
  const double kx = k, ky = d.bic[k - 1];
  plot::VLine("K*", kx, {.role = plot::Role::kReference, .thickness = 1.0f, .dashed = true});
  plot::Markers("K*", &kx, &ky, 1, {.role = plot::Role::kReference, .shape = plot::Marker::kDiamond, .size = 5.0f});
  // the label halfway up the marker line, clear of the curves below and the legend above
  const std::string label = "K* = " + std::to_string(k);
  plot::Text(kx, 0.5 * (d.bic.front() + ky), label.c_str(), {6, 0}, plot::palette::kYellow);
  plot::End();
}

void ScorePlot(const GalleryData& d, const GalleryState& g, ImVec2 size) {
  // a fixed y range: scores of different trainees stay comparable
  if (!plot::Begin("##scores", size, {.title = "Attempts", .x = {.label = "attempt", .integer = true},
                                      .y = {.label = "log-likelihood per sample", .fixed = true, .range = {-20, -6}},
                                      .legend = false, .automation_name = "gallery.scores"}))
    return;
  const int n = static_cast<int>(d.trial.size());
  plot::Bars("score", d.trial.data(), d.trial_loglik.data(), n, 0.7, {.role = plot::Role::kTrainee});
  // labelled in place instead of a legend: the session names need the top of the plot
  plot::HLine("expected", g.expected_loglik, {.role = plot::Role::kReference, .dashed = true});
  plot::Text(n + 0.4, g.expected_loglik, "expected", {-ImGui::CalcTextSize("expected").x, -2}, plot::palette::kYellow);
  // sessions: guided 1-4, eyes closed 5-8, unguided 9-12
  for (double x : {4.5, 8.5}) plot::VLine("##session", x, {.color = IM_COL32(255, 255, 255, 90), .thickness = 1.0f});
  // session names just under the top edge
  const ImVec2 below(4, ImGui::GetFontSize() + 4);
  plot::Text(0.5, -6.0, "guided", below, IM_COL32(180, 180, 180, 255));
  plot::Text(4.5, -6.0, "eyes closed", below, IM_COL32(180, 180, 180, 255));
  plot::Text(8.5, -6.0, "unguided", below, IM_COL32(180, 180, 180, 255));
  plot::End();
}

// the controls of the canned parameters, and the gauges
GalleryIntents Controls(const GalleryState& g) {
  GalleryIntents out;
  ImGui::TextUnformatted("Force gauge");
  ForceGauge("gallery.gauge", "Grip force", g.force_N, kLimit_N);
  ForceGauge("gallery.gauge_high", "Near the limit", 6.3, kLimit_N);
  ForceGauge("gallery.gauge_over", "Clamped", 9.4, kLimit_N);
  ImGui::Spacing();
  ImGui::Separator();
  ImGui::Spacing();
  ImGui::TextUnformatted("Canned parameters");
  const float label_w = ImGui::GetFontSize() * 9.0f;
  ImGui::PushItemWidth(ImGui::GetContentRegionAvail().x - label_w);
  float force = static_cast<float>(g.force_N);
  if (ImGui::SliderFloat("grip force (N)", &force, 0.0f, 10.0f, "%.1f")) out.force_N = force;
  Expose("gallery.force");
  int k = g.chosen_k;
  if (ImGui::SliderInt("chosen K", &k, 1, 8)) out.chosen_k = k;
  Expose("gallery.chosen_k");
  double expected = g.expected_loglik;
  if (ImGui::InputDouble("expected score", &expected, 0.0, 0.0, "%.2f", ImGuiInputTextFlags_EnterReturnsTrue))
    out.expected_loglik = expected;
  Expose("gallery.expected_loglik");
  ImGui::PopItemWidth();
  bool band = g.show_band;
  if (ImGui::Checkbox("GMR ±2σ band", &band)) out.show_band = band;
  Expose("gallery.show_band");
  return out;
}

void PlotsTab(const Snapshot& s, GalleryView* view, GalleryIntents* out) {
  const GalleryData& d = view->data;
  const GalleryState& g = s.app.gallery;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const float row1 = std::floor(avail.y * 0.54f), row2 = std::floor(avail.y - row1 - ImGui::GetStyle().ItemSpacing.y);
  const float w_wide = std::floor((avail.x - gap) * 0.62f);
  XyzPlot(d, g, ImVec2(w_wide, row1));
  ImGui::SameLine();
  TopViewPlot(d, ImVec2(avail.x - w_wide - gap, row1));
  const float w3 = std::floor((avail.x - 2 * gap) / 3);
  BicPlot(d, g, ImVec2(w3, row2));
  ImGui::SameLine();
  ScorePlot(d, g, ImVec2(w3, row2));
  ImGui::SameLine();
  // scrolls when the window is too small for all of it
  ImGui::BeginChild("##controls", ImVec2(avail.x - 2 * w3 - 2 * gap, row2), false);
  const GalleryIntents c = Controls(g);
  ImGui::EndChild();
  if (c.force_N) out->force_N = c.force_N;
  if (c.chosen_k) out->chosen_k = c.chosen_k;
  if (c.expected_loglik) out->expected_loglik = c.expected_loglik;
  if (c.show_band) out->show_band = c.show_band;
}

}  // namespace

SceneDescription GalleryScene(const GalleryData& d, const GalleryState& g) {
  SceneDescription scene;
  // the Falcon's workspace: about a 10 cm cube around the centre
  scene.boxes.push_back({Eigen::Vector3d(-0.05, -0.055, -0.05), Eigen::Vector3d(0.05, 0.055, 0.05),
                         {0.55f, 0.57f, 0.62f, 1.0f}});
  const auto polyline = [](const Eigen::Matrix3Xd& m, Rgba color, float width) {
    ScenePolyline l;
    for (int i = 0; i < m.cols(); ++i) l.points_D_m.push_back(m.col(i));
    l.color = color;
    l.width_px = width;
    return l;
  };
  for (const Eigen::Matrix3Xd& demo : d.demos_m)
    scene.polylines.push_back(polyline(demo, FromColor(plot::RoleColor(plot::Role::kTeacher), 1.0f), 1.0f));
  scene.polylines.push_back(polyline(d.attempt_m, FromColor(plot::RoleColor(plot::Role::kTrainee), 1.0f), 2.0f));
  const Rgba model = FromColor(plot::RoleColor(plot::Role::kModel), 1.0f);
  for (int k = 0; k < d.gmm.K(); ++k) {
    const Eigen::Vector3d mean = d.gmm.means.row(k).transpose();
    scene.ellipsoids.push_back({mean, d.gmm.covariances[k], 1.0, {model.r, model.g, model.b, 0.6f}});
    scene.ellipsoids.push_back({mean, d.gmm.covariances[k], 2.0, {model.r, model.g, model.b, 0.18f}});
  }
  SceneTube tube;
  for (int i = 0; i < d.gmr_mean_m.cols(); ++i) tube.mean_D_m.push_back(d.gmr_mean_m.col(i));
  tube.covariance_m2 = d.gmr_cov_m2;
  tube.k_sigma = 2.0;
  tube.color = FromColor(plot::palette::kYellow, 0.22f);
  tube.mean_color = FromColor(plot::palette::kYellow, 1.0f);
  scene.tubes.push_back(std::move(tube));
  // the grip on the attempt, pulled toward the reproduction by the guidance force
  const int i = static_cast<int>(d.attempt_m.cols() * 3 / 8);
  const Eigen::Vector3d grip = d.attempt_m.col(i);
  const Eigen::Vector3d pull = (d.gmr_mean_m.col(i) - grip).normalized();
  scene.spheres.push_back({grip, 0.0035, FromColor(plot::palette::kVermillion, 1.0f)});
  scene.arrows.push_back(ForceArrow(grip, pull * g.force_N, 0.008, {0.95f, 0.95f, 0.95f, 1.0f}));
  return scene;
}

Intents DrawGallery(const Snapshot& s, GalleryView* view, SceneRenderer* renderer) {
  Intents intents;
  const GalleryState& g = s.app.gallery;
  // the state drives the tabs until ImGui shows the state's tab; after that a click on a tab
  // becomes an intent
  const bool request = !view->tab_synced;
  std::optional<GalleryTab> shown;
  if (ImGui::BeginTabBar("##gallery_tabs")) {
    const bool plots = ImGui::BeginTabItem("Plots", nullptr,
                                           request && g.tab == GalleryTab::kPlots ? ImGuiTabItemFlags_SetSelected : 0);
    Expose("gallery.tab.plots");
    if (plots) {
      shown = GalleryTab::kPlots;
      PlotsTab(s, view, &intents.gallery);
      ImGui::EndTabItem();
    }
    const bool scene = ImGui::BeginTabItem("3-D scene", nullptr,
                                           request && g.tab == GalleryTab::kScene ? ImGuiTabItemFlags_SetSelected : 0);
    Expose("gallery.tab.scene");
    if (scene) {
      shown = GalleryTab::kScene;
      ImGui::TextDisabled("drag to orbit, wheel to zoom, double-click to reset");
      SceneView("gallery.scene", GalleryScene(view->data, g), &view->scene, renderer, ImVec2(0, 0));
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  if (shown && *shown == g.tab) view->tab_synced = true;
  else if (shown && view->tab_synced) intents.gallery.tab = *shown;
  return intents;
}

}  // namespace hst::ui
