// The Trainee screen's history: for the picked trainee and skill, the score of every stored trial
// per phase (training = guided, playback = unguided) and condition, as in the paper's Figs. 11-12,
// with the expected-likelihood line; the eyes-open vs eyes-closed comparison the paper reports
// (relative difference of the mean log-likelihoods); sessions that could not be read; CSV and PNG
// export.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "ui/test_hooks.h"
#include "ui/trainee_figures.h"
#include "ui/trainee_panels.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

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
  // the titles name the phase only here; the exported figure also names the trainee and skill
  for (core::SessionPhase phase : {core::SessionPhase::kTraining, core::SessionPhase::kPlayback}) {
    FigureSpec figure = HistoryFigure(t, phase);
    figure.title = phase == core::SessionPhase::kTraining ? "Training" : "Playback";
    DrawFigure(figure, ImVec2(chart_w, size.y));
    ImGui::SameLine();
  }
  ImGui::SameLine();
  ImGui::BeginChild("##trainee_history_side", ImVec2(side_w, size.y), false);
  ImGui::TextDisabled("History (%d trials)", static_cast<int>(t.history.history.rows.size()));
  ImGui::Separator();
  Comparison(t);
  ImGui::Spacing();
  ImGui::BeginDisabled(t.trainee.empty());
  if (ImGui::Button("Export CSV")) out->trainee.export_csv = true;
  Expose("trainee.export_csv");
  ImGui::SameLine();
  if (ImGui::Button("Export PNG")) out->trainee.export_png = true;
  Expose("trainee.export_png");
  ImGui::EndDisabled();
  if (!t.history.exported_csv.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("%s", t.history.exported_csv.c_str());
    ImGui::PopTextWrapPos();
    Expose("trainee.exported_csv");  // a path: masked in golden images
  }
  if (!t.history.exported_png.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("%s", t.history.exported_png.c_str());
    ImGui::PopTextWrapPos();
    Expose("trainee.exported_png");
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
