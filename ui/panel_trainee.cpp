// The Trainee screen's frame and its left column: the trainee and skill pickers on top, the skill's
// model with a GMR preview, the session plan (phase, condition, trials, schedule) and its
// Start / Resume / Cancel controls with the live progress of the trial.
//
// [SECTION] helpers
// [SECTION] top bar
// [SECTION] skill
// [SECTION] session
// [SECTION] screen
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "ui/imgui_setup.h"
#include "ui/teacher_panels.h"
#include "ui/test_hooks.h"
#include "ui/trainee_panels.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

// [SECTION] helpers

constexpr double kMm = 1000.0;
constexpr const char* kAxisNames[] = {"x", "y", "z"};

void SectionTitle(const char* text) {
  ImGui::Spacing();
  ImGui::TextDisabled("%s", text);
  ImGui::Separator();
}

ImVec4 Rgb(ImU32 c) { return ImGui::ColorConvertU32ToFloat4(c); }

// [SECTION] top bar

void TopBar(const Snapshot& s, TraineeView* view, Intents* out) {
  const TraineeState& t = s.app.trainee;
  const float font = ImGui::GetFontSize();
  const bool running = t.run.stage == RunStage::kRunning;
  ImGui::PushFont(HeadingFont());
  ImGui::TextUnformatted("Trainee");
  ImGui::PopFont();
  ImGui::SameLine(0, font * 1.5f);
  ImGui::BeginDisabled(running);
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("Trainee");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(font * 10.0f);
  if (ImGui::BeginCombo("##trainee", t.trainee.empty() ? "(none)" : t.trainee.c_str())) {
    for (const std::string& name : t.trainees) {
      if (ImGui::Selectable(name.c_str(), name == t.trainee)) out->trainee.select_trainee = name;
      Expose("trainee.pick." + name);
    }
    ImGui::EndCombo();
  }
  Expose("trainee.pick");
  ImGui::SameLine();
  if (ImGui::Button("New trainee")) {
    view->naming_trainee = !view->naming_trainee;
    view->focus_field = view->naming_trainee;
    view->new_trainee[0] = '\0';
  }
  Expose("trainee.new");
  if (view->naming_trainee) {
    ImGui::SameLine();
    if (view->focus_field) {
      ImGui::SetKeyboardFocusHere();
      view->focus_field = false;
    }
    ImGui::SetNextItemWidth(font * 9.0f);
    if (ImGui::InputText("##new_trainee_name", view->new_trainee, sizeof view->new_trainee,
                         ImGuiInputTextFlags_EnterReturnsTrue) &&
        view->new_trainee[0] != '\0') {
      out->trainee.create_trainee = std::string(view->new_trainee);
      view->naming_trainee = false;
    }
    Expose("trainee.new_name");
  }
  ImGui::SameLine(0, font * 1.5f);
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("Skill");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(font * 14.0f);
  if (ImGui::BeginCombo("##trainee_skill", t.skill.name.empty() ? "(none)" : t.skill.name.c_str())) {
    for (const std::string& name : t.skills) {
      if (ImGui::Selectable(name.c_str(), name == t.skill.name)) out->trainee.select_skill = name;
      Expose("trainee.skill." + name);
    }
    ImGui::EndCombo();
  }
  Expose("trainee.skill");
  ImGui::EndDisabled();
  ImGui::SameLine(std::max(ImGui::GetCursorPosX() + font, ImGui::GetWindowContentRegionMax().x - font * 26.0f));
  ImGui::AlignTextToFramePadding();
  DeviceStatusLine(s.app.device);
}

// [SECTION] skill

void GmrPreview(const TraineeSkillView& skill, ImVec2 size) {
  const char* input = "input";
  if (skill.model) {
    switch (skill.model->preprocessing.time) {
      case core::TimeNormalisation::kKeep: input = "time (s)"; break;
      case core::TimeNormalisation::kUnit: input = "normalised time"; break;
      case core::TimeNormalisation::kStep: input = "step"; break;
    }
  }
  if (!plot::Begin("##trainee_gmr", size, {.title = "Target: GMR mean ±2σ", .x = {.label = input, .pad = 0.0},
                                           .y = {.label = "mm"}, .automation_name = "trainee.gmr"}))
    return;
  const ReproductionView& r = skill.reproduction;
  const int n = static_cast<int>(r.t_s.size());
  std::vector<double> mean(n), lo(n), hi(n);
  for (int c = 0; c < 3 && n > 0; ++c) {
    for (int i = 0; i < n; ++i) {
      mean[i] = r.mean_D_m(i, c) * kMm;
      const double sd2 = 2.0 * std::sqrt(std::max(0.0, r.covariance_m2[i](c, c))) * kMm;
      lo[i] = mean[i] - sd2;
      hi[i] = mean[i] + sd2;
    }
    const ImU32 color = plot::AutoColor(c);
    plot::Band(kAxisNames[c], r.t_s.data(), lo.data(), hi.data(), n, {.color = color});
    plot::Line(kAxisNames[c], r.t_s.data(), mean.data(), n, {.color = color, .thickness = 1.5f});
  }
  plot::End();
}

void SkillSummary(const Snapshot& s, float width) {
  const TraineeSkillView& skill = s.app.trainee.skill;
  SectionTitle("Skill");
  if (!skill.error.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(Rgb(plot::palette::kVermillion), "%s", skill.error.c_str());
    ImGui::PopTextWrapPos();
    return;
  }
  if (!skill.model) {
    ImGui::TextDisabled(skill.name.empty() ? "Pick a skill." : "No model.");
    return;
  }
  const core::SkillModel& m = *skill.model;
  ImGui::Text("K = %d components · %d demos", m.K(), skill.demos);
  Expose("trainee.skill_summary");
  if (m.expected_loglik_mean) ImGui::Text("expected log-likelihood %.2f", *m.expected_loglik_mean);
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextDisabled("%s", skill.note.empty() ? skill.source.c_str() : skill.note.c_str());
  ImGui::PopTextWrapPos();
  Expose("trainee.skill_source");  // a path: masked in golden images
  GmrPreview(skill, ImVec2(width, std::floor(ImGui::GetFontSize() * 9.0f)));
}

// [SECTION] session

void PlanControls(const Snapshot& s, Intents* out) {
  const TraineeState& t = s.app.trainee;
  const float font = ImGui::GetFontSize();
  SessionSettings p = t.settings;
  int phase = p.phase == core::SessionPhase::kTraining ? 0 : 1;
  ImGui::RadioButton("Training (guided)", &phase, 0);
  Expose("trainee.phase.training");
  ImGui::SameLine();
  ImGui::RadioButton("Playback", &phase, 1);
  Expose("trainee.phase.playback");
  p.phase = phase == 0 ? core::SessionPhase::kTraining : core::SessionPhase::kPlayback;
  int condition = p.condition == core::SessionCondition::kEyesOpen ? 0 : 1;
  ImGui::RadioButton("Eyes open", &condition, 0);
  Expose("trainee.condition.eyes-open");
  ImGui::SameLine();
  ImGui::RadioButton("Eyes closed", &condition, 1);
  Expose("trainee.condition.eyes-closed");
  p.condition = condition == 0 ? core::SessionCondition::kEyesOpen : core::SessionCondition::kEyesClosed;
  // the labels stand apart, so a click on the item lands in the number
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("trials");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(font * 3.0f);
  ImGui::InputInt("##trials", &p.trials, 0, 0);
  Expose("trainee.trials");
  p.trials = std::clamp(p.trials, 1, 50);
  ImGui::SameLine(0, font);
  ImGui::TextUnformatted("countdown s");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(font * 3.0f);
  ImGui::InputInt("##countdown", &p.countdown_s, 0, 0);
  Expose("trainee.countdown");
  p.countdown_s = std::clamp(p.countdown_s, 1, 10);
  if (p.phase == core::SessionPhase::kTraining) {
    ImGui::SetNextItemWidth(font * 11.0f);
    if (ImGui::BeginCombo("schedule", core::ScheduleKindName(p.schedule))) {
      for (core::ScheduleKind k :
           {core::ScheduleKind::kConstant, core::ScheduleKind::kFading, core::ScheduleKind::kAssistAsNeeded}) {
        if (ImGui::Selectable(core::ScheduleKindName(k), k == p.schedule)) p.schedule = k;
        Expose(std::string("trainee.schedule.") + core::ScheduleKindName(k));
      }
      ImGui::EndCombo();
    }
    Expose("trainee.schedule");
    const float w = font * 8.0f;
    float a = 0.0f, b = 0.0f;
    switch (p.schedule) {
      case core::ScheduleKind::kConstant:
        a = static_cast<float>(p.gain);
        ImGui::SetNextItemWidth(w);
        if (ImGui::SliderFloat("gain", &a, 0.0f, 1.5f, "%.2f")) p.gain = a;
        Expose("trainee.gain");
        break;
      case core::ScheduleKind::kFading:
        a = static_cast<float>(p.fade_first);
        b = static_cast<float>(p.fade_last);
        ImGui::SetNextItemWidth(w);
        if (ImGui::SliderFloat("first gain", &a, 0.0f, 1.5f, "%.2f")) p.fade_first = a;
        Expose("trainee.fade_first");
        ImGui::SetNextItemWidth(w);
        if (ImGui::SliderFloat("last gain", &b, 0.0f, 1.5f, "%.2f")) p.fade_last = b;
        Expose("trainee.fade_last");
        break;
      case core::ScheduleKind::kAssistAsNeeded:
        a = static_cast<float>(p.assist_inside_sigma);
        b = static_cast<float>(p.assist_outside_sigma);
        ImGui::SetNextItemWidth(w);
        if (ImGui::SliderFloat("free inside (σ)", &a, 0.0f, 3.0f, "%.1f")) p.assist_inside_sigma = a;
        Expose("trainee.assist_inside");
        ImGui::SetNextItemWidth(w);
        if (ImGui::SliderFloat("full help (σ)", &b, 0.5f, 6.0f, "%.1f")) p.assist_outside_sigma = b;
        Expose("trainee.assist_outside");
        break;
    }
  } else {
    ImGui::TextDisabled("no force but the walls; hold the centre\nbutton from start to end");
  }
  if (!(p == t.settings)) out->trainee.settings = p;
}

const char* StageText(LiveStage s) {
  switch (s) {
    case LiveStage::kPreparing: return "preparing";
    case LiveStage::kMovingToStart: return "moving to the start";
    case LiveStage::kCountdown: return "countdown";
    case LiveStage::kGuiding: return "guiding";
    case LiveStage::kReleasing: return "releasing";
    case LiveStage::kWaiting: return "waiting for the centre button";
    case LiveStage::kAttempt: return "attempt";
    case LiveStage::kDone: return "done";
  }
  return "";
}

void RunControls(const Snapshot& s, Intents* out) {
  const TraineeState& t = s.app.trainee;
  const SessionRunView& run = t.run;
  const float font = ImGui::GetFontSize();
  const bool running = run.stage == RunStage::kRunning;
  if (running) {
    ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.70f, 0.20f, 0.06f, 1.0f));
    if (ImGui::Button("Cancel", ImVec2(font * 7.0f, 0))) out->trainee.cancel = true;
    ImGui::PopStyleColor();
    Expose("trainee.cancel");
    const int trial = std::min(run.trial, run.plan.trials - 1);
    char text[96];
    if (run.live == LiveStage::kCountdown)
      std::snprintf(text, sizeof text, "trial %d of %d: %d", trial + 1, run.plan.trials,
                    static_cast<int>(std::ceil(run.countdown_left_s - 1e-9)));
    else
      std::snprintf(text, sizeof text, "trial %d of %d: %s", trial + 1, run.plan.trials, StageText(run.live));
    ImGui::SameLine();
    ImGui::TextUnformatted(text);
    Expose("trainee.progress_text");
    ImGui::ProgressBar(static_cast<float>(run.progress), ImVec2(-1.0f, 0), "");
    Expose("trainee.progress");
    return;
  }
  const bool can = !t.trainee.empty() && t.skill.model && s.app.device.connected;
  ImGui::BeginDisabled(!can);
  if (ImGui::Button("Start", ImVec2(font * 7.0f, 0))) out->trainee.start = true;
  Expose("trainee.start");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!can || t.resumable.empty());
  if (ImGui::Button("Resume")) out->trainee.resume = true;
  if (ImGui::IsItemHovered() && !t.resumable.empty()) ImGui::SetTooltip("continue %s", t.resumable.c_str());
  Expose("trainee.resume");
  ImGui::EndDisabled();
  if (!s.app.device.connected) ImGui::TextDisabled("no device: connect one (F3)");
  else if (t.trainee.empty()) ImGui::TextDisabled("create or pick a trainee");
  if (!run.message.empty() && run.stage != RunStage::kDone) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(Rgb(run.stage == RunStage::kCancelled ? plot::palette::kOrange : plot::palette::kVermillion),
                       "%s", run.message.c_str());
    ImGui::PopTextWrapPos();
    Expose("trainee.run_message");
  } else if (run.stage == RunStage::kDone) {
    ImGui::Text("Session complete: %d trials", static_cast<int>(run.results.size()));
  }
}

}  // namespace

void TraineeSessionControls(const Snapshot& s, Intents* out) {
  const float width = ImGui::GetContentRegionAvail().x;
  SkillSummary(s, width);
  SectionTitle("Session");
  ImGui::BeginDisabled(s.app.trainee.run.stage == RunStage::kRunning);
  PlanControls(s, out);
  ImGui::EndDisabled();
  ImGui::Spacing();
  RunControls(s, out);
}

// [SECTION] screen

Intents DrawTraineeScreen(const Snapshot& s, TraineeView* view, SceneRenderer* renderer) {
  Intents intents;
  const float font = ImGui::GetFontSize();
  TopBar(s, view, &intents);
  for (const std::string& p : s.app.trainee.problems)
    ImGui::TextColored(Rgb(plot::palette::kOrange), "%s", p.c_str());

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImGuiStyle& style = ImGui::GetStyle();
  const float left_w = std::floor(std::min(font * 20.0f, avail.x * 0.3f));
  ImGui::BeginChild("##trainee_left", ImVec2(left_w, avail.y), false);
  TraineeSessionControls(s, &intents);
  ImGui::EndChild();
  ImGui::SameLine();

  const float right_w = avail.x - left_w - style.ItemSpacing.x;
  ImGui::BeginChild("##trainee_right", ImVec2(right_w, avail.y), false);
  const float top_h = std::floor(avail.y * 0.55f);
  const float view_w = std::floor((right_w - style.ItemSpacing.x) * 0.58f);
  TraineeLiveView(s, view, renderer, ImVec2(view_w, top_h));
  ImGui::SameLine();
  TraineeScoreTable(s, view, ImVec2(right_w - view_w - style.ItemSpacing.x, top_h));
  TraineeHistoryPane(s, &intents, ImVec2(right_w, avail.y - top_h - style.ItemSpacing.y));
  ImGui::EndChild();
  return intents;
}

}  // namespace hst::ui
