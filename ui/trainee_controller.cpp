#include "ui/trainee_controller.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/skill_lookup.h"
#include "core/trainee_history.h"
#include "ui/image_io.h"
#include "ui/session_job.h"
#include "ui/trainee_figures.h"
#include "ui/teacher_scene.h"

namespace hst::ui {

namespace {

std::string BundledSkills(const AppState& state) {
  return state.assets_dir.empty() ? std::string() : (std::filesystem::path(state.assets_dir) / "skills").string();
}

bool Performing(LiveStage s) {
  return s == LiveStage::kGuiding || s == LiveStage::kWaiting || s == LiveStage::kAttempt;
}

}  // namespace

TraineeController::TraineeController(DeviceSession& device) : device_(device) {}

TraineeController::~TraineeController() {
  // the worker ends before the app closes the device it borrowed
  job_.reset();
}

void TraineeController::Post(AppState* state, std::string text, Severity severity) {
  state->status = {std::move(text), severity, state->time_s};
}

void TraineeController::Start(AppState* state) {
  started_ = true;
  TraineeState& t = state->trainee;
  if (state->workspace_dir.empty()) return;
  store_ = std::make_unique<core::TraineeStore>(state->workspace_dir);
  t.problems.clear();
  t.trainees = store_->TraineeNames(&t.problems);
  t.skills = core::SkillNames(state->workspace_dir, BundledSkills(*state));
  // what the command line asked for, else the first of each
  std::string skill = t.skill.name;
  if (std::find(t.skills.begin(), t.skills.end(), skill) == t.skills.end()) skill = t.skills.empty() ? "" : t.skills.front();
  t.skill = {};
  if (!skill.empty()) SelectSkill(skill, state);
  std::string trainee = t.trainee;
  if (std::find(t.trainees.begin(), t.trainees.end(), trainee) == t.trainees.end())
    trainee = t.trainees.empty() ? "" : t.trainees.front();
  t.trainee.clear();
  if (!trainee.empty()) SelectTrainee(trainee, state);
}

void TraineeController::SelectTrainee(const std::string& name, AppState* state) {
  TraineeState& t = state->trainee;
  t.trainee = name;
  t.run = {};
  t.history = {};
  ReloadHistory(state);
  FindResumable(state);
}

void TraineeController::SelectSkill(const std::string& name, AppState* state) {
  TraineeState& t = state->trainee;
  t.skill = {};
  t.skill.name = name;
  t.run = {};
  try {
    core::LocatedSkill located = core::LocateSkill(state->workspace_dir, name, BundledSkills(*state));
    t.skill.demos = located.model.training ? located.model.training->demos : 0;
    t.skill.source = located.source;
    t.skill.note = located.note;
    t.skill.reproduction = ReproduceSkill(located.model);
    t.skill.model = std::move(located.model);
  } catch (const core::InputError& e) {
    t.skill.error = e.what();
    Post(state, std::string("Skill ") + name + ": " + e.what(), Severity::kError);
  }
  ReloadHistory(state);
  FindResumable(state);
}

void TraineeController::ReloadHistory(AppState* state) {
  TraineeHistoryView& h = state->trainee.history;
  h.history = {};
  h.comparisons.clear();
  if (!store_ || state->trainee.trainee.empty() || state->trainee.skill.name.empty()) return;
  try {
    h.history = core::LoadTraineeHistory(*store_, state->trainee.trainee, state->trainee.skill.name);
    h.comparisons = core::CompareConditions(h.history);
  } catch (const core::InputError& e) {
    h.history.problems.push_back(e.what());
  }
}

void TraineeController::FindResumable(AppState* state) {
  TraineeState& t = state->trainee;
  t.resumable.clear();
  if (!store_ || t.trainee.empty() || t.skill.name.empty()) return;
  try {
    t.resumable = store_->FindResumable(t.trainee, PlanFromSettings(t.settings, t.skill.name));
  } catch (const core::InputError& e) {
    Post(state, e.what(), Severity::kWarning);
  }
}

void TraineeController::StartSession(bool resume, AppState* state) {
  TraineeState& t = state->trainee;
  if (job_) return;
  if (t.trainee.empty()) return Post(state, "Create or pick a trainee first", Severity::kWarning);
  if (!t.skill.model) return Post(state, "Pick a skill with a model first", Severity::kWarning);
  if (!device_.connected()) return Post(state, "Connect a device first (Device screen, F3)", Severity::kWarning);
  if (!state->forces_enabled)
    return Post(state, "Forces are off (emergency force-off): enable them before a session", Severity::kWarning);
  if (state->device.recording) return Post(state, "A demonstration is being recorded: stop it first", Severity::kWarning);
  if (resume && t.resumable.empty()) return Post(state, "No unfinished session of this kind to resume", Severity::kWarning);

  SessionJobSetup setup;
  setup.workspace_root = state->workspace_dir;
  std::vector<TrialResult> earlier;
  try {
    if (resume) {
      setup.session = store_->LoadSession(t.trainee, t.resumable);
      setup.model = store_->LoadSessionModel(t.trainee, t.resumable);
      for (const core::TrialRecord& r : setup.session.trials)
        earlier.push_back({r, store_->LoadTrialTrajectory(t.trainee, setup.session.id, r)});
    } else {
      core::SessionPlan plan = PlanFromSettings(t.settings, t.skill.name);
      plan.device = state->device.spec;
      setup.model = *t.skill.model;
      setup.session = store_->CreateSession(t.trainee, plan, setup.model);
    }
  } catch (const core::InputError& e) {
    return Post(state, std::string("Cannot start the session: ") + e.what(), Severity::kError);
  }
  dev::HapticDevice* device = device_.Lend();
  if (!device) return Post(state, "The device is busy: stop the recording first", Severity::kWarning);
  setup.runner.virtual_time = !device_.realtime();
  setup.runner.countdown_s = std::clamp(t.settings.countdown_s, 1, 10);
  setup.runner.servo.safety.user_cap_N = state->device.force_cap_N;

  SessionRunView& run = t.run;
  run = {};
  run.stage = RunStage::kRunning;
  run.session_id = setup.session.id;
  run.plan = setup.session.plan;
  run.trial = setup.session.next_trial();
  run.results = std::move(earlier);
  run.p_D_m = state->device.p_D_m;
  const std::string what = std::string(core::SessionPhaseName(run.plan.phase)) + ", " +
                           core::SessionConditionName(run.plan.condition) + ", " + std::to_string(run.plan.trials) +
                           " trials";
  job_ = std::make_unique<SessionJob>(*device, std::move(setup));
  stopping_ = false;
  Post(state, (resume ? "Resumed " : "Started ") + run.session_id + " (" + what + ")");
}

void TraineeController::CollectJob(AppState* state) {
  SessionRunView& run = state->trainee.run;
  const SessionJobProgress p = job_->progress();
  const LiveStage before = run.live;
  run.trial = p.trial;
  run.live = p.stage;
  run.countdown_left_s = p.countdown_left_s;
  run.progress = p.progress;
  run.p_D_m = p.p_D_m;
  // a cue at the start and at the end of each movement (what an eyes-closed trainee goes by)
  if (Performing(run.live) != Performing(before)) {
    ++run.cues;
    run.cue_go = Performing(run.live);
  }
  if (run.live == LiveStage::kMovingToStart || run.live == LiveStage::kCountdown || run.live == LiveStage::kWaiting)
    run.live_path_D_m.clear();
  for (const Eigen::Vector3d& q : job_->TakeTrail()) run.live_path_D_m.push_back(q);
  const std::vector<core::TrialRecord> trials = job_->TakeTrials();
  for (const core::TrialRecord& r : trials) {
    TrialResult result{r, {}};
    try {
      result.trajectory = store_->LoadTrialTrajectory(state->trainee.trainee, run.session_id, r);
    } catch (const core::InputError& e) {
      Post(state, e.what(), Severity::kWarning);
    }
    run.results.push_back(std::move(result));
    run.live_path_D_m.clear();
  }
  if (!trials.empty()) ReloadHistory(state);
}

void TraineeController::FinishJob(AppState* state) {
  SessionRunView& run = state->trainee.run;
  const SessionJobOutcome outcome = job_->outcome();
  job_.reset();
  stopping_ = false;
  std::string error;
  if (!device_.Reclaim(state->forces_enabled, state->device.force_cap_N, &error))
    Post(state, "The device did not restart after the session: " + error, Severity::kError);
  run.live = LiveStage::kDone;
  run.live_path_D_m.clear();
  run.message = outcome.error;
  const std::string done = std::to_string(run.results.size()) + " of " + std::to_string(run.plan.trials) + " trials";
  if (outcome.complete) {
    run.stage = RunStage::kDone;
    Post(state, "Session " + run.session_id + " complete (" + done + ")");
  } else if (outcome.cancelled) {
    run.stage = RunStage::kCancelled;
    Post(state, "Session stopped after " + done + "; Resume continues it", Severity::kWarning);
  } else {
    run.stage = RunStage::kFailed;
    Post(state, "Session stopped (" + done + "): " + outcome.error, Severity::kError);
  }
  ReloadHistory(state);
  FindResumable(state);
}

void TraineeController::ExportCsv(AppState* state) {
  TraineeState& t = state->trainee;
  if (!store_ || t.trainee.empty()) return Post(state, "Pick a trainee first", Severity::kWarning);
  try {
    const std::string name = "history-" + (t.skill.name.empty() ? std::string("all") : t.skill.name) + ".csv";
    const std::string path = (std::filesystem::path(store_->TraineeDir(t.trainee)) / name).string();
    core::WriteFileAtomic(path, core::HistoryCsv(t.history.history));
    t.history.exported_csv = path;
    Post(state, "Exported " + std::to_string(t.history.history.rows.size()) + " trials to " + name);
  } catch (const core::InputError& e) {
    Post(state, std::string("CSV export failed: ") + e.what(), Severity::kError);
  }
}

void TraineeController::ExportPng(AppState* state) {
  TraineeState& t = state->trainee;
  if (!store_ || t.trainee.empty()) return Post(state, "Pick a trainee first", Severity::kWarning);
  if (!render_figures_)
    return Post(state, "PNG export needs the app's OpenGL renderer, which this host does not have", Severity::kError);
  try {
    const std::string name = "history-" + (t.skill.name.empty() ? std::string("all") : t.skill.name) + ".png";
    const std::string path = (std::filesystem::path(store_->TraineeDir(t.trainee)) / name).string();
    std::filesystem::create_directories(store_->TraineeDir(t.trainee));
    // both phases stacked, at a size that reads well in a report
    const Image image = render_figures_(HistoryFigures(t), 1000, 900);
    std::string error;
    if (!WritePng(path, image, &error)) return Post(state, "PNG export failed: " + error, Severity::kError);
    t.history.exported_png = path;
    Post(state, "Exported the history charts to " + name);
  } catch (const std::exception& e) {
    // FigureRenderError (no context, no framebuffer objects, a GL error) or a file error
    Post(state, std::string("PNG export failed: ") + e.what(), Severity::kError);
  }
}

void TraineeController::BeforeFrame(double dt_s, AppState* state) {
  if (!started_) Start(state);
  if (!job_) return;
  job_->Grant(dt_s);
  CollectJob(state);
  if (job_->done()) FinishJob(state);
}

void TraineeController::Apply(const Intents& in, AppState* state) {
  TraineeState& t = state->trainee;
  // safety first: the force-off reaches the runner's loop at its next poll
  if (in.force_off && job_) {
    job_->EmergencyStop();
    stopping_ = true;
  }
  // the device is about to close or change: end the session and give the device back first
  if ((in.device.disconnect || in.device.connect) && job_) {
    job_->Cancel();
    while (!job_->done()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    CollectJob(state);
    FinishJob(state);
  }
  const TraineeIntents& i = in.trainee;
  if (i.cancel && job_ && !stopping_) {
    job_->Cancel();
    stopping_ = true;
    Post(state, "Stopping: the trial in progress is not stored");
  }
  if (!store_) {
    if (i.create_trainee || i.start || i.resume)
      Post(state, "No workspace folder: start with --workspace DIR", Severity::kWarning);
    return;
  }
  const bool running = job_ != nullptr;
  if (running && (i.select_trainee || i.select_skill || i.create_trainee || i.start || i.resume)) {
    return Post(state, "A session is running: cancel it first", Severity::kWarning);
  }
  try {
    if (i.create_trainee) {
      store_->CreateTrainee(*i.create_trainee);
      t.trainees = store_->TraineeNames(&t.problems);
      SelectTrainee(*i.create_trainee, state);
      Post(state, "Created trainee " + *i.create_trainee);
    }
  } catch (const core::InputError& e) {
    Post(state, e.what(), Severity::kError);
  }
  if (i.select_trainee && *i.select_trainee != t.trainee) SelectTrainee(*i.select_trainee, state);
  if (i.select_skill && *i.select_skill != t.skill.name) SelectSkill(*i.select_skill, state);
  if (i.settings && !(*i.settings == t.settings)) {
    t.settings = *i.settings;
    FindResumable(state);
  }
  if (i.start) StartSession(false, state);
  if (i.resume) StartSession(true, state);
  if (i.export_csv) ExportCsv(state);
  if (i.export_png) ExportPng(state);
}

}  // namespace hst::ui
