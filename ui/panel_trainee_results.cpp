// The Trainee screen's live part: the 3-D view of the target with the live grip and the attempt
// overlaid (eyes-open), or, while an eyes-closed session runs, a black panel with a large
// "EYES CLOSED" notice and only the start/stop cue; beside it the table of this session's trials.
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <string>

#include "ui/imgui_setup.h"
#include "ui/test_hooks.h"
#include "ui/trainee_panels.h"
#include "ui/trainee_scene.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

constexpr double kMm = 1000.0;
constexpr ImU32 kNoticeText = IM_COL32(235, 235, 235, 255);
constexpr ImU32 kQuietText = IM_COL32(150, 150, 150, 255);

// what the trainee is told now: a countdown number, GO while the hand moves, STOP after it
struct Cue {
  std::string text;
  ImU32 color = kNoticeText;
  bool big = true;
};

Cue CueFor(const SessionRunView& run) {
  switch (run.live) {
    case LiveStage::kCountdown:
      return {std::to_string(std::max(1, static_cast<int>(std::ceil(run.countdown_left_s - 1e-9)))), kNoticeText, true};
    case LiveStage::kGuiding:
    case LiveStage::kWaiting:
    case LiveStage::kAttempt: return {"GO", plot::palette::kBluishGreen, true};
    case LiveStage::kReleasing:
    case LiveStage::kDone: return {"STOP", plot::palette::kVermillion, true};
    case LiveStage::kPreparing:
    case LiveStage::kMovingToStart: return {"get ready", kQuietText, false};
  }
  return {};
}

// text centred horizontally in [x0, x1] with its top at y; exposed as name
void CentredText(ImDrawList* dl, ImFont* font, float size_px, float x0, float x1, float y, ImU32 color,
                 const std::string& text, const char* name) {
  const ImVec2 ts = font->CalcTextSizeA(size_px, FLT_MAX, 0.0f, text.c_str());
  const ImVec2 pos(std::floor(0.5f * (x0 + x1 - ts.x)), std::floor(y));
  dl->AddText(font, size_px, pos, color, text.c_str());
  ExposeRect(name, pos, ImVec2(pos.x + ts.x, pos.y + ts.y));
}

void EyesClosedNotice(const SessionRunView& run, ImVec2 size) {
  ImGui::InvisibleButton("##eyes_closed", size);
  Expose("trainee.blank");
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(lo, hi, IM_COL32(0, 0, 0, 255));
  const float font = ImGui::GetFontSize();
  const float h = hi.y - lo.y;
  CentredText(dl, HeadingFont(), font * 3.2f, lo.x, hi.x, lo.y + h * 0.18f, kNoticeText, "EYES CLOSED",
              "trainee.blank.title");
  const Cue cue = CueFor(run);
  CentredText(dl, HeadingFont(), cue.big ? font * 5.0f : font * 1.6f, lo.x, hi.x, lo.y + h * 0.45f, cue.color,
              cue.text, "trainee.cue");
  char line[96];
  std::snprintf(line, sizeof line, "trial %d of %d · follow the hand, not the screen",
                std::min(run.trial, run.plan.trials - 1) + 1, run.plan.trials);
  CentredText(dl, ImGui::GetFont(), font, lo.x, hi.x, hi.y - font * 2.2f, kQuietText, line, "trainee.blank.footer");
}

}  // namespace

void TraineeLiveView(const Snapshot& s, TraineeView* view, SceneRenderer* renderer, ImVec2 size) {
  const TraineeState& t = s.app.trainee;
  if (EyesClosedBlanking(t)) return EyesClosedNotice(t.run, size);
  SceneView("trainee.scene", TraineeScene(s.app, view->shown_trial), &view->scene, renderer, size);
  // what is happening, in the view's corner
  const ImVec2 lo = ImGui::GetItemRectMin();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float font = ImGui::GetFontSize();
  const ImVec2 at(lo.x + font * 0.6f, lo.y + font * 0.4f);
  dl->AddText(at, plot::palette::kYellow, "target (GMR mean ±2σ)");
  dl->AddText(ImVec2(at.x, at.y + font * 1.2f), plot::RoleColor(plot::Role::kTrainee), "attempt");
  if (t.run.stage == RunStage::kRunning) {
    const Cue cue = CueFor(t.run);
    const float px = cue.big ? font * 3.0f : font * 1.4f;
    const ImVec2 ts = HeadingFont()->CalcTextSizeA(px, FLT_MAX, 0.0f, cue.text.c_str());
    const ImVec2 pos(ImGui::GetItemRectMax().x - ts.x - font, lo.y + font * 0.4f);
    dl->AddText(HeadingFont(), px, pos, cue.color, cue.text.c_str());
    ExposeRect("trainee.cue", pos, ImVec2(pos.x + ts.x, pos.y + ts.y));
  }
}

void TraineeScoreTable(const Snapshot& s, TraineeView* view, ImVec2 size) {
  const SessionRunView& run = s.app.trainee.run;
  ImGui::BeginChild("##trainee_scores", size, true);
  if (run.session_id.empty()) {
    ImGui::TextDisabled("Scores of each trial appear here.");
  } else {
    ImGui::TextUnformatted(run.session_id.c_str());
    Expose("trainee.session_id");
  }
  constexpr ImGuiTableFlags kFlags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH |
                                     ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_ScrollY;
  const float table_h = ImGui::GetContentRegionAvail().y;
  if (!run.results.empty() && ImGui::BeginTable("##scores", 6, kFlags, ImVec2(0, table_h))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    for (const char* h : {"#", "log-lik", "expected", "RMSE mm", "DTW mm", "Δt s"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    const int n = static_cast<int>(run.results.size());
    const int shown = view->shown_trial >= 0 && view->shown_trial < n ? view->shown_trial : n - 1;
    for (int i = 0; i < n; ++i) {
      const core::TrialRecord& r = run.results[i].record;
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      char label[16];
      std::snprintf(label, sizeof label, "%d", r.index + 1);
      if (ImGui::Selectable(label, i == shown, ImGuiSelectableFlags_SpanAllColumns)) view->shown_trial = i;
      Expose("trainee.score." + std::to_string(r.index + 1));
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", r.score.loglik_mean);
      ImGui::TableNextColumn();
      if (r.expected_loglik_mean) ImGui::Text("%.2f", *r.expected_loglik_mean);
      else ImGui::TextDisabled("-");
      ImGui::TableNextColumn();
      ImGui::Text("%.1f", r.score.rmse * kMm);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f", r.score.dtw * kMm);
      ImGui::TableNextColumn();
      if (r.score.duration_error) ImGui::Text("%+.2f", *r.score.duration_error);
      else ImGui::TextDisabled("-");
    }
    ImGui::EndTable();
    Expose("trainee.scores");
  }
  ImGui::EndChild();
}

}  // namespace hst::ui
