// The Teacher screen: pick or create a skill, record demonstrations (3-2-1 countdown, grip button,
// or the scripted expert hands-free), keep/discard/rename/replay them, fit the model with an
// estimated K, and see the demonstrations, the GMM and the GMR reproduction with its uncertainty.
//
// [SECTION] helpers
// [SECTION] skill bar
// [SECTION] demonstrations
// [SECTION] recording
// [SECTION] fit
// [SECTION] plots
// [SECTION] screen
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ui/imgui_setup.h"
#include "ui/shortcuts.h"
#include "ui/teacher_panels.h"
#include "ui/teacher_scene.h"
#include "ui/test_hooks.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

// [SECTION] helpers

constexpr double kMm = 1000.0;
constexpr const char* kAxisNames[] = {"x", "y", "z"};

std::string WithShortcut(const char* label, Action action) {
  const std::string key = ShortcutLabel(action);
  return key.empty() ? label : std::string(label) + " (" + key + ")";
}

void SectionTitle(const char* text) {
  ImGui::Spacing();
  ImGui::TextDisabled("%s", text);
  ImGui::Separator();
}

// a one-line text field that opens below a button; true when Enter committed a non-empty text
bool NameField(const char* automation_name, char* buffer, std::size_t size, bool* focus) {
  if (*focus) {
    ImGui::SetKeyboardFocusHere();
    *focus = false;
  }
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 12.0f);
  const bool entered = ImGui::InputText(automation_name, buffer, size, ImGuiInputTextFlags_EnterReturnsTrue);
  Expose(automation_name);
  return entered && buffer[0] != '\0';
}

// [SECTION] skill bar

void SkillBar(const Snapshot& s, TeacherView* view, Intents* out) {
  const TeacherState& t = s.app.teacher;
  const float font = ImGui::GetFontSize();
  ImGui::PushFont(HeadingFont());
  ImGui::TextUnformatted("Teacher");
  ImGui::PopFont();
  ImGui::SameLine(0, font * 1.5f);
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("Skill");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(font * 14.0f);
  if (ImGui::BeginCombo("##skill", t.skill.name.empty() ? "(none)" : t.skill.name.c_str())) {
    for (const std::string& name : t.skills) {
      if (ImGui::Selectable(name.c_str(), name == t.skill.name)) out->teacher.select_skill = name;
      Expose("teacher.skill." + name);
    }
    ImGui::EndCombo();
  }
  Expose("teacher.skill");
  ImGui::SameLine();
  if (ImGui::Button("New skill")) {
    view->naming_skill = !view->naming_skill;
    view->focus_field = view->naming_skill;
    view->new_skill[0] = '\0';
  }
  Expose("teacher.new_skill");
  if (view->naming_skill) {
    ImGui::SameLine();
    if (NameField("##new_skill_name", view->new_skill, sizeof view->new_skill, &view->focus_field)) {
      out->teacher.create_skill = std::string(view->new_skill);
      view->naming_skill = false;
    }
    Expose("teacher.new_skill_name");
  }
  // the device, right-aligned
  ImGui::SameLine(std::max(ImGui::GetCursorPosX() + font, ImGui::GetWindowContentRegionMax().x - font * 26.0f));
  ImGui::AlignTextToFramePadding();
  DeviceStatusLine(s.app.device);
}

// [SECTION] demonstrations

void DemoList(const Snapshot& s, TeacherView* view, Intents* out, float height) {
  const TeacherState& t = s.app.teacher;
  const int n = t.skill.demos.demo_count();
  char title[96];
  std::snprintf(title, sizeof title, "Demonstrations (%d)", n);
  SectionTitle(title);
  ImGui::BeginChild("##demos", ImVec2(0, height), true);
  if (n == 0) ImGui::TextDisabled(t.skill.name.empty() ? "Create or choose a skill." : "None yet: press Record.");
  for (int m = 0; m < n; ++m) {
    const core::DemoFile& f = t.skill.files[m];
    char row[128];
    std::snprintf(row, sizeof row, "%-14s %5.2f s", f.name.c_str(), f.duration_s);
    ImGui::PushID(m);
    if (ImGui::Selectable(row, m == t.selected_demo)) out->teacher.select_demo = m == t.selected_demo ? -1 : m;
    Expose("teacher.demo." + f.name);
    ImGui::PopID();
  }
  ImGui::EndChild();
  Expose("teacher.demos");

  const bool selected = t.selected_demo >= 0 && t.selected_demo < n;
  const std::string name = selected ? t.skill.files[t.selected_demo].name : "";
  ImGui::BeginDisabled(!selected);
  if (ImGui::Button("Discard")) out->teacher.discard_demo = name;
  Expose("teacher.discard");
  ImGui::SameLine();
  if (ImGui::Button("Rename")) {
    view->renaming = !view->renaming;
    view->focus_field = view->renaming;
    std::snprintf(view->rename, sizeof view->rename, "%s", name.c_str());
  }
  Expose("teacher.rename");
  ImGui::SameLine();
  if (ImGui::Button("Replay")) out->teacher.replay_demo = name;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("play it back on the device (record-and-replay)");
  Expose("teacher.replay");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(t.skill.discarded.empty());
  if (ImGui::Button("Undo")) out->teacher.restore_demo = t.skill.discarded.back();
  Expose("teacher.undo_discard");
  ImGui::EndDisabled();
  if (view->renaming && selected) {
    if (NameField("##rename", view->rename, sizeof view->rename, &view->focus_field)) {
      out->teacher.rename_demo = std::make_pair(name, std::string(view->rename));
      view->renaming = false;
    }
    Expose("teacher.rename_field");
  }
}

// [SECTION] recording

void RecordControls(const Snapshot& s, Intents* out) {
  const TeacherState& t = s.app.teacher;
  const DeviceView& d = s.app.device;
  SectionTitle("Record");
  const float font = ImGui::GetFontSize();
  const bool can = d.connected && !t.skill.name.empty();
  std::string label;
  if (d.recording) label = WithShortcut("Stop", Action::kRecord);
  else if (t.countdown_s > 0) label = "Cancel";
  else if (d.scripted_expert) label = WithShortcut("Record (expert)", Action::kRecord);
  else label = WithShortcut("Record", Action::kRecord);
  ImGui::BeginDisabled(!can);
  const bool hot = d.recording || t.countdown_s > 0;
  if (hot) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.70f, 0.20f, 0.06f, 1.0f));
  if (ImGui::Button(label.c_str(), ImVec2(font * 9.0f, 0))) RequestAction(Action::kRecord, out);
  Expose("teacher.record");
  if (hot) ImGui::PopStyleColor();
  if (d.scripted_expert) {
    ImGui::SameLine();
    if (ImGui::Button("3 demos")) out->teacher.expert_demos = 3;
    Expose("teacher.expert_three");
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  // what is happening, in words and numbers
  if (t.countdown_s > 0) {
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(plot::palette::kOrange), "starting in %d",
                       static_cast<int>(std::ceil(t.countdown_s - 1e-9)));
  } else if (d.recording) {
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(plot::palette::kVermillion), "REC %.1f s", d.recording_s);
  } else if (t.expert_demos_pending > 0) {
    ImGui::TextDisabled("expert: %d to go", t.expert_demos_pending);
  } else if (!d.connected) {
    ImGui::TextDisabled("no device");
  } else {
    ImGui::TextDisabled(d.scripted_expert ? "hands-free" : "or grip button");
  }
  Expose("teacher.record_state");
  if (d.mouse_hand && d.connected) {
    if (const auto target = GripPad("teacher.grip_pad", d, std::floor(font * 8.0f))) out->device.hand_target_D_m = *target;
    ImGui::SameLine();
    ImGui::TextDisabled("drag: move the\nsimulated hand\nwheel: depth");
  }
}

// [SECTION] fit

void FitControls(const Snapshot& s, Intents* out) {
  const TeacherState& t = s.app.teacher;
  SectionTitle("Fit");
  const float font = ImGui::GetFontSize();
  FitSettings f = t.fit_settings;
  const float w = font * 7.0f;
  ImGui::SetNextItemWidth(w);
  ImGui::SliderInt("resample T", &f.resample, 10, 400);
  Expose("teacher.fit.resample");
  ImGui::SetNextItemWidth(w);
  ImGui::SliderInt("smoothing W", &f.smooth, 1, 25);
  Expose("teacher.fit.smooth");
  ImGui::Checkbox("DTW alignment", &f.align_dtw);
  Expose("teacher.fit.dtw");
  ImGui::SetNextItemWidth(font * 14.0f);
  if (ImGui::BeginCombo("K", KStrategyTitle(f.strategy))) {
    for (KStrategy k : kAllKStrategies) {
      if (ImGui::Selectable(KStrategyTitle(k), k == f.strategy)) f.strategy = k;
      Expose(std::string("teacher.fit.strategy.") + KStrategyName(k));
    }
    ImGui::EndCombo();
  }
  Expose("teacher.fit.strategy");
  if (f.strategy == KStrategy::kBicLambda) {
    ImGui::SetNextItemWidth(w);
    float lambda = static_cast<float>(f.lambda);
    if (ImGui::SliderFloat("λ", &lambda, 0.001f, 1.0f, "%.3f", ImGuiSliderFlags_Logarithmic)) f.lambda = lambda;
    Expose("teacher.fit.lambda");
  }
  if (f.strategy == KStrategy::kFixed) {
    ImGui::SetNextItemWidth(w);
    ImGui::SliderInt("components", &f.fixed_k, 1, 30);
    Expose("teacher.fit.k");
  }
  if (!(f == t.fit_settings)) out->teacher.fit_settings = f;

  const bool running = t.fit.stage == FitStage::kRunning;
  if (running) {
    ImGui::ProgressBar(static_cast<float>(t.fit.progress), ImVec2(font * 10.0f, 0), t.fit.progress_text.c_str());
    Expose("teacher.fit.progress");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) out->teacher.cancel_fit = true;
    Expose("teacher.fit.cancel");
  } else {
    ImGui::BeginDisabled(t.skill.demos.demo_count() < 2);
    if (ImGui::Button(WithShortcut("Fit model", Action::kFitModel).c_str())) RequestAction(Action::kFitModel, out);
    Expose("teacher.fit");
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!t.skill.model || t.skill.model_on_disk);
    if (ImGui::Button(WithShortcut("Save model", Action::kSaveModel).c_str())) RequestAction(Action::kSaveModel, out);
    Expose("teacher.save_model");
    ImGui::EndDisabled();
  }
  if (t.fit.stage == FitStage::kFailed || t.fit.stage == FitStage::kCancelled) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(plot::palette::kVermillion), "%s", t.fit.message.c_str());
    ImGui::PopTextWrapPos();
  }

  // the summary of the model on screen
  if (!t.skill.model) {
    ImGui::TextDisabled("No model yet.");
    return;
  }
  const core::SkillModel& m = *t.skill.model;
  ImGui::Text("K = %d components   %s", m.K(), t.skill.model_on_disk ? "(saved)" : "(not saved)");
  Expose("teacher.summary.k");
  if (m.training) {
    ImGui::Text("log-likelihood %.1f   BIC %.1f", m.training->loglik, m.training->bic);
    ImGui::Text("%d demos, %d points, EM %d iterations", m.training->demos, m.training->n, m.training->iterations);
  }
  if (m.selection) {
    const auto dir = m.selection->chosen.find("direction");
    ImGui::Text("chosen by %s", m.selection->method.c_str());
    if (dir != m.selection->chosen.end()) {
      ImGui::SameLine();
      ImGui::Text("· direction change: K = %d", dir->second);
    }
  }
  if (t.fit.stage == FitStage::kDone) {
    ImGui::TextDisabled("fit time %.2f s", t.fit.seconds);
    Expose("teacher.summary.time");  // machine-dependent: masked in golden images
  }
  for (const std::string& note : t.fit.notes) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(plot::palette::kOrange), "%s", note.c_str());
    ImGui::PopTextWrapPos();
  }
}

// [SECTION] plots

void XyzPlot(const Snapshot& s, ImVec2 size) {
  const TeacherState& t = s.app.teacher;
  const DeviceView& d = s.app.device;
  if (!plot::Begin("##teacher_xyz", size, {.title = "Position against time", .x = {.label = "time (s)", .pad = 0.0},
                                           .y = {.label = "position (mm)"}, .automation_name = "teacher.xyz"}))
    return;
  std::vector<double> tt, v;
  for (int c = 0; c < 3; ++c) {
    const ImU32 color = plot::AutoColor(c);
    for (int m = 0; m < t.skill.demos.demo_count(); ++m) {
      const core::Demonstration& demo = t.skill.demos.demos[m];
      const int T = demo.samples();
      tt.assign(demo.input.data(), demo.input.data() + T);
      v.resize(static_cast<std::size_t>(T));
      for (int i = 0; i < T; ++i) v[i] = demo.values(i, c) * kMm;
      const bool selected = m == t.selected_demo;
      plot::Line((std::string("##demo ") + kAxisNames[c]).c_str(), tt.data(), v.data(), T,
                 {.color = plot::WithAlpha(color, selected ? 0.9f : 0.3f), .thickness = selected ? 2.0f : 1.0f});
    }
    if (!t.reproduction.empty()) {
      const int n = static_cast<int>(t.reproduction.t_s.size());
      std::vector<double> mean(n), lo(n), hi(n);
      for (int i = 0; i < n; ++i) {
        mean[i] = t.reproduction.mean_D_m(i, c) * kMm;
        const double sd2 = 2.0 * std::sqrt(std::max(0.0, t.reproduction.covariance_m2[i](c, c))) * kMm;
        lo[i] = mean[i] - sd2;
        hi[i] = mean[i] + sd2;
      }
      plot::Band(kAxisNames[c], t.reproduction.t_s.data(), lo.data(), hi.data(), n, {.color = color});
      plot::Line(kAxisNames[c], t.reproduction.t_s.data(), mean.data(), n, {.color = color, .thickness = 2.0f});
    }
    if (d.live_path_D_m.size() >= 2) {
      const int n = static_cast<int>(d.live_path_D_m.size());
      v.resize(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) v[i] = d.live_path_D_m[i](c) * kMm;
      plot::Line("recording", d.live_t_s.data(), v.data(), n, {.color = plot::palette::kOrange, .thickness = 1.5f});
    }
  }
  plot::End();
}

void BicPlot(const Snapshot& s, ImVec2 size) {
  const TeacherState& t = s.app.teacher;
  const std::optional<core::SelectionRecord>* sel =
      t.skill.model ? &t.skill.model->selection : nullptr;
  const bool lambda = t.fit_settings.strategy == KStrategy::kBicLambda;
  if (!plot::Begin("##teacher_bic", size, {.title = "Choosing K", .x = {.label = "components K", .integer = true},
                                           .y = {.label = lambda ? "BIC-λ" : "BIC"}, .automation_name = "teacher.bic"}))
    return;
  if (sel && *sel && !(*sel)->table.empty()) {
    const core::SelectionRecord& r = **sel;
    std::vector<double> ks, bic;
    for (const core::SelectionRow& row : r.table) {
      ks.push_back(row.K);
      bic.push_back(lambda ? row.bic_lambda : row.bic);
    }
    const int n = static_cast<int>(ks.size());
    plot::Line(lambda ? "BIC-λ" : "BIC", ks.data(), bic.data(), n);
    plot::Markers(lambda ? "BIC-λ" : "BIC", ks.data(), bic.data(), n);
    const auto dir = r.chosen.find("direction");
    if (dir != r.chosen.end() && dir->second > 0)
      plot::VLine("direction change", dir->second, {.role = plot::Role::kTeacher, .thickness = 1.0f, .dashed = true});
    const int k = r.K;
    const auto it = std::find(ks.begin(), ks.end(), static_cast<double>(k));
    if (it != ks.end()) {
      const double kx = k, ky = bic[static_cast<std::size_t>(it - ks.begin())];
      plot::VLine("K*", kx, {.role = plot::Role::kReference, .thickness = 1.0f, .dashed = true});
      plot::Markers("K*", &kx, &ky, 1, {.role = plot::Role::kReference, .shape = plot::Marker::kDiamond, .size = 5.0f});
      const std::string label = "K* = " + std::to_string(k);
      plot::Text(kx, 0.5 * (bic.front() + ky), label.c_str(), {6, 0}, plot::palette::kYellow);
    }
  } else {
    const char* text = t.skill.model ? "no K sweep in this model" : "fit to see BIC against K";
    plot::Text(0.5, 0.5, text, {-0.5f * ImGui::CalcTextSize(text).x, 0}, IM_COL32(160, 160, 160, 255));
  }
  plot::End();
}

}  // namespace

// [SECTION] screen

Intents DrawTeacherScreen(const Snapshot& s, TeacherView* view, SceneRenderer* renderer) {
  Intents intents;
  const float font = ImGui::GetFontSize();
  SkillBar(s, view, &intents);
  for (const std::string& p : s.app.teacher.workspace_problems)
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(plot::palette::kOrange), "%s", p.c_str());

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const float left_w = std::floor(std::min(font * 22.0f, avail.x * 0.36f));
  ImGui::BeginChild("##teacher_left", ImVec2(left_w, avail.y), false);
  DemoList(s, view, &intents, std::floor(std::max(font * 5.0f, avail.y * 0.24f)));
  RecordControls(s, &intents);
  FitControls(s, &intents);
  ImGui::EndChild();
  ImGui::SameLine();

  const float right_w = avail.x - left_w - gap;
  ImGui::BeginChild("##teacher_right", ImVec2(right_w, avail.y), false);
  const float scene_h = std::floor(avail.y * 0.56f);
  SceneView("teacher.scene", TeacherScene(s.app), &view->scene, renderer, ImVec2(right_w, scene_h));
  const float plot_h = avail.y - scene_h - ImGui::GetStyle().ItemSpacing.y;
  const float xyz_w = std::floor((right_w - gap) * 0.6f);
  XyzPlot(s, ImVec2(xyz_w, plot_h));
  ImGui::SameLine();
  BicPlot(s, ImVec2(right_w - xyz_w - gap, plot_h));
  ImGui::EndChild();
  return intents;
}

}  // namespace hst::ui
