#include "ui/trainee_figures.h"

#include <optional>
#include <string>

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

}  // namespace

FigureSpec HistoryFigure(const TraineeState& t, core::SessionPhase phase) {
  FigureSpec f;
  const bool training = phase == core::SessionPhase::kTraining;
  f.title = training ? "Training" : "Playback";
  if (!t.trainee.empty()) f.title += " · " + t.trainee + " · " + t.skill.name;
  f.automation_name = training ? "trainee.history.training" : "trainee.history.playback";
  f.x = {.label = "trial", .integer = true};
  f.y = {.label = "log-lik."};
  for (core::SessionCondition c : {core::SessionCondition::kEyesOpen, core::SessionCondition::kEyesClosed}) {
    FigureLine line{.label = core::SessionConditionName(c), .color = ConditionColor(c)};
    for (const core::HistoryRow& r : t.history.history.rows)
      if (r.phase == phase && r.condition == c) {
        line.x.push_back(static_cast<double>(line.x.size() + 1));
        line.y.push_back(r.trial.score.loglik_mean);
      }
    if (line.x.empty()) continue;
    line.thickness = 1.5f;
    f.markers.push_back({.label = line.label, .x = line.x, .y = line.y, .color = line.color, .size = 3.5f});
    f.lines.push_back(std::move(line));
  }
  if (const std::optional<double> expected = ExpectedLine(t))
    f.references.push_back({.label = "expected", .y = *expected, .thickness = 1.0f});
  return f;
}

std::vector<FigureSpec> HistoryFigures(const TraineeState& t) {
  return {HistoryFigure(t, core::SessionPhase::kTraining), HistoryFigure(t, core::SessionPhase::kPlayback)};
}

}  // namespace hst::ui
