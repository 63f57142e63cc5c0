#include "ui/teacher_state.h"

#include <cmath>

namespace hst::ui {

void MergeInto(DeviceIntents* into, const DeviceIntents& o) {
  if (o.connect) into->connect = o.connect;
  into->disconnect = into->disconnect || o.disconnect;
  into->refresh = into->refresh || o.refresh;
  if (o.hand_target_D_m) into->hand_target_D_m = o.hand_target_D_m;
  if (o.force_cap_N) into->force_cap_N = o.force_cap_N;
}

void MergeInto(TeacherIntents* into, const TeacherIntents& o) {
  if (o.select_skill) into->select_skill = o.select_skill;
  if (o.create_skill) into->create_skill = o.create_skill;
  if (o.select_demo) into->select_demo = o.select_demo;
  if (o.discard_demo) into->discard_demo = o.discard_demo;
  if (o.restore_demo) into->restore_demo = o.restore_demo;
  if (o.rename_demo) into->rename_demo = o.rename_demo;
  if (o.replay_demo) into->replay_demo = o.replay_demo;
  // a button and its shortcut in the same frame are one request, not a start and a stop
  into->record = into->record || o.record;
  into->stop_recording = into->stop_recording || o.stop_recording;
  if (o.expert_demos) into->expert_demos = o.expert_demos;
  if (o.fit_settings) into->fit_settings = o.fit_settings;
  into->fit = into->fit || o.fit;
  into->cancel_fit = into->cancel_fit || o.cancel_fit;
  into->save_model = into->save_model || o.save_model;
  if (o.save_notes) into->save_notes = o.save_notes;
}

const char* KStrategyName(KStrategy s) {
  switch (s) {
    case KStrategy::kAuto: return "auto";
    case KStrategy::kDirection: return "direction";
    case KStrategy::kBicSweep: return "bic";
    case KStrategy::kBicLambda: return "bic-lambda";
    case KStrategy::kIncremental: return "incremental";
    case KStrategy::kFixed: return "fixed";
  }
  return "auto";
}

const char* KStrategyTitle(KStrategy s) {
  switch (s) {
    case KStrategy::kAuto: return "Auto (BIC, direction cross-check)";
    case KStrategy::kDirection: return "Direction change (paper)";
    case KStrategy::kBicSweep: return "BIC sweep";
    case KStrategy::kBicLambda: return "BIC-lambda sweep (thesis)";
    case KStrategy::kIncremental: return "Incremental k-means";
    case KStrategy::kFixed: return "Fixed K";
  }
  return "";
}

namespace {

const char* FitStageName(FitStage s) {
  switch (s) {
    case FitStage::kIdle: return "idle";
    case FitStage::kRunning: return "running";
    case FitStage::kDone: return "done";
    case FitStage::kFailed: return "failed";
    case FitStage::kCancelled: return "cancelled";
  }
  return "idle";
}

}  // namespace

std::vector<std::string> TeacherStateKeys() {
  return {"device.connected", "device.spec",    "device.health",     "device.recording",   "device.fault",
          "teacher.skill",    "teacher.skills", "teacher.demos",     "teacher.discarded",  "teacher.selected_demo",
          "teacher.fit",      "teacher.k",      "teacher.model_saved", "teacher.countdown", "teacher.expert_pending",
          "teacher.strategy", "teacher.problems"};
}

std::optional<std::string> TeacherStateValue(const TeacherState& t, const DeviceView& d, std::string_view key) {
  const auto flag = [](bool b) { return std::string(b ? "true" : "false"); };
  if (key == "device.connected") return flag(d.connected);
  if (key == "device.spec") return d.spec;
  if (key == "device.health") return d.health;
  if (key == "device.recording") return flag(d.recording);
  if (key == "device.fault") return d.fault;
  if (key == "teacher.skill") return t.skill.name;
  if (key == "teacher.skills") return std::to_string(t.skills.size());
  if (key == "teacher.demos") return std::to_string(t.skill.demos.demo_count());
  if (key == "teacher.discarded") return std::to_string(t.skill.discarded.size());
  if (key == "teacher.selected_demo")
    return t.selected_demo >= 0 && t.selected_demo < static_cast<int>(t.skill.files.size())
               ? t.skill.files[t.selected_demo].name
               : std::string();
  if (key == "teacher.fit") return std::string(FitStageName(t.fit.stage));
  if (key == "teacher.k") return t.skill.model ? std::to_string(t.skill.model->K()) : std::string("0");
  if (key == "teacher.model_saved") return flag(t.skill.model && t.skill.model_on_disk);
  if (key == "teacher.countdown") return std::to_string(static_cast<int>(std::ceil(t.countdown_s - 1e-9)));
  if (key == "teacher.expert_pending") return std::to_string(t.expert_demos_pending);
  if (key == "teacher.strategy") return std::string(KStrategyName(t.fit_settings.strategy));
  if (key == "teacher.problems") return std::to_string(t.skill.problems.size() + t.workspace_problems.size());
  return std::nullopt;
}

}  // namespace hst::ui
