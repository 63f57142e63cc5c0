// The Trainee screen's history: for the picked trainee and skill, the score of every stored trial
// per phase (training = guided, playback = unguided) and condition, as in the paper's Figs. 11-12,
// with the expected-likelihood line; the eyes-open vs eyes-closed comparison the paper reports
// (relative difference of the mean log-likelihoods); sessions that could not be read; CSV export.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "ui/test_hooks.h"
#include "ui/trainee_panels.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

ImU32 ConditionColor(core::SessionCondition c) {
  return c == core::SessionCondition::kEyesOpen ? plot::palette::kSkyBlue : plot::palette::kReddishPurple;
}

// the line a trial aims at: the teacher's demos' score as stored with the trials, else the model's
std::optional<double> ExpectedLine(const TraineeState& t) {
  for (const core::HistoryRow& r : t.history.history.rows)
    if (r.trial.expected_loglik_mean) return r.trial.expected_loglik_mean;
  if (t.skill.model) return t.skill.model->expected_loglik_mean;
  return std::nullopt;
}

void PhaseChart(const TraineeState& t, core::SessionPhase phase, const char* title, const char* name, ImVec2 size) {
  if (!plot::Begin(name, size, {.title = title, .x = {.label = "trial", .integer = true},
                                .y = {.label = "log-lik."}, .automation_name = name}))
    return;
  bool any = false;
  for (core::SessionCondition c : {core::SessionCondition::kEyesOpen, core::SessionCondition::kEyesClosed}) {
    std::vector<double> x, y;
    for (const core::HistoryRow& r : t.history.history.rows)
      if (r.phase == phase && r.condition == c) {
        x.push_back(static_cast<double>(x.size() + 1));
        y.push_back(r.trial.score.loglik_mean);
      }
    if (x.empty()) continue;
    any = true;
    const char* label = core::SessionConditionName(c);
    const int n = static_cast<int>(x.size());
    plot::Line(label, x.data(), y.data(), n, {.color = ConditionColor(c)});
    plot::Markers(label, x.data(), y.data(), n, {.color = ConditionColor(c)});
  }
  if (const std::optional<double> expected = ExpectedLine(t))
    plot::HLine("expected", *expected, {.role = plot::Role::kReference, .thickness = 1.0f, .dashed = true});
  if (!any) {
    const char* text = "no trials yet";
    plot::Text(0.5, ExpectedLine(t).value_or(0.5), text, {-0.5f * ImGui::CalcTextSize(text).x, 12},
               IM_COL32(160, 160, 160, 255));
  }
  plot::End();
}

void Comparison(const TraineeState& t) {
  if (t.history.comparisons.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("eyes-open vs eyes-closed: needs trials in both conditions");
    ImGui::PopTextWrapPos();
    return;
  }
  ImGui::TextDisabled("eyes-open vs eyes-closed");
  for (const core::ConditionComparison& c : t.history.comparisons) {
    ImGui::Text("%s: %+.1f %%", core::SessionPhaseName(c.phase), 100.0 * c.relative_difference);
    ImGui::TextDisabled("  %.2f (%d) vs %.2f (%d)", c.eyes_open_mean, c.eyes_open_trials, c.eyes_closed_mean,
                        c.eyes_closed_trials);
    Expose(std::string("trainee.compare.") + core::SessionPhaseName(c.phase));
  }
}

}  // namespace

void TraineeHistoryPane(const Snapshot& s, Intents* out, ImVec2 size) {
  const TraineeState& t = s.app.trainee;
  const ImGuiStyle& style = ImGui::GetStyle();
  const float font = ImGui::GetFontSize();
  const float side_w = std::floor(std::min(font * 17.0f, size.x * 0.3f));
  const float chart_w = std::floor((size.x - side_w - 2.0f * style.ItemSpacing.x) * 0.5f);
  PhaseChart(t, core::SessionPhase::kTraining, "Training", "trainee.history.training", ImVec2(chart_w, size.y));
  ImGui::SameLine();
  PhaseChart(t, core::SessionPhase::kPlayback, "Playback", "trainee.history.playback", ImVec2(chart_w, size.y));
  ImGui::SameLine();
  ImGui::BeginChild("##trainee_history_side", ImVec2(side_w, size.y), false);
  ImGui::TextDisabled("History (%d trials)", static_cast<int>(t.history.history.rows.size()));
  ImGui::Separator();
  Comparison(t);
  ImGui::Spacing();
  ImGui::BeginDisabled(t.trainee.empty());
  if (ImGui::Button("Export CSV")) out->trainee.export_csv = true;
  Expose("trainee.export_csv");
  ImGui::EndDisabled();
  if (!t.history.exported_csv.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("%s", t.history.exported_csv.c_str());
    ImGui::PopTextWrapPos();
    Expose("trainee.exported_csv");  // a path: masked in golden images
  }
  const std::vector<std::string>& problems = t.history.history.problems;
  if (!problems.empty()) {
    ImGui::Spacing();
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(plot::palette::kOrange), "%d file(s) skipped:",
                       static_cast<int>(problems.size()));
    Expose("trainee.history_problems");
    ImGui::PushTextWrapPos(0.0f);
    for (const std::string& p : problems) ImGui::TextDisabled("%s", p.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::EndChild();
}

}  // namespace hst::ui
