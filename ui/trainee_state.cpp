#include "ui/trainee_state.h"

#include <algorithm>
#include <cstdio>

namespace hst::ui {

void MergeInto(TraineeIntents* into, const TraineeIntents& o) {
  if (o.create_trainee) into->create_trainee = o.create_trainee;
  if (o.select_trainee) into->select_trainee = o.select_trainee;
  if (o.select_skill) into->select_skill = o.select_skill;
  if (o.settings) into->settings = o.settings;
  into->start = into->start || o.start;
  into->resume = into->resume || o.resume;
  into->cancel = into->cancel || o.cancel;
  into->export_csv = into->export_csv || o.export_csv;
  into->export_png = into->export_png || o.export_png;
}

const char* RunStageName(RunStage s) {
  switch (s) {
    case RunStage::kIdle: return "idle";
    case RunStage::kRunning: return "running";
    case RunStage::kDone: return "done";
    case RunStage::kFailed: return "failed";
    case RunStage::kCancelled: return "cancelled";
  }
  return "idle";
}

const char* LiveStageName(LiveStage s) {
  switch (s) {
    case LiveStage::kPreparing: return "preparing";
    case LiveStage::kMovingToStart: return "moving-to-start";
    case LiveStage::kCountdown: return "countdown";
    case LiveStage::kGuiding: return "guiding";
    case LiveStage::kReleasing: return "releasing";
    case LiveStage::kWaiting: return "waiting";
    case LiveStage::kAttempt: return "attempt";
    case LiveStage::kDone: return "done";
  }
  return "preparing";
}

core::SessionPlan PlanFromSettings(const SessionSettings& s, const std::string& skill) {
  core::SessionPlan plan;
  plan.skill = skill;
  plan.phase = s.phase;
  plan.condition = s.condition;
  plan.trials = std::clamp(s.trials, 1, 50);
  core::GuidanceSchedule& g = plan.schedule;
  g.kind = s.schedule;
  g.gain = std::max(0.0, s.gain);
  g.fading.first_gain = std::max(0.0, s.fade_first);
  g.fading.last_gain = std::max(0.0, s.fade_last);
  g.fading.trials = plan.trials;
  g.assist.inside_sigma = std::max(0.0, s.assist_inside_sigma);
  g.assist.outside_sigma = std::max(g.assist.inside_sigma + 0.1, s.assist_outside_sigma);
  return plan;
}

bool EyesClosedBlanking(const TraineeState& t) {
  return t.run.stage == RunStage::kRunning && t.run.plan.condition == core::SessionCondition::kEyesClosed;
}

std::vector<std::string> TraineeStateKeys() {
  return {"trainee.name",      "trainee.trainees", "trainee.skill",     "trainee.k",         "trainee.run",
          "trainee.stage",     "trainee.trial",    "trainee.results", "trainee.planned",    "trainee.blanked",   "trainee.session",
          "trainee.resumable", "trainee.history",  "trainee.problems",  "trainee.condition", "trainee.phase"};
}

std::optional<std::string> TraineeStateValue(const TraineeState& t, std::string_view key) {
  if (key == "trainee.name") return t.trainee;
  if (key == "trainee.trainees") return std::to_string(t.trainees.size());
  if (key == "trainee.skill") return t.skill.name;
  if (key == "trainee.k") return t.skill.model ? std::to_string(t.skill.model->K()) : std::string("0");
  if (key == "trainee.run") return std::string(RunStageName(t.run.stage));
  if (key == "trainee.stage") return std::string(LiveStageName(t.run.live));
  if (key == "trainee.trial") return std::to_string(t.run.trial);
  if (key == "trainee.results") return std::to_string(t.run.results.size());
  if (key == "trainee.planned") return std::to_string(t.settings.trials);
  if (key == "trainee.blanked") return std::string(EyesClosedBlanking(t) ? "true" : "false");
  if (key == "trainee.session") return t.run.session_id;
  if (key == "trainee.resumable") return t.resumable;
  if (key == "trainee.history") return std::to_string(t.history.history.rows.size());
  if (key == "trainee.problems") return std::to_string(t.history.history.problems.size() + t.problems.size());
  if (key == "trainee.condition") return std::string(core::SessionConditionName(t.settings.condition));
  if (key == "trainee.phase") return std::string(core::SessionPhaseName(t.settings.phase));
  return std::nullopt;
}

}  // namespace hst::ui
