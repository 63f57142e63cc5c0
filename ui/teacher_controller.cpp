#include "ui/teacher_controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/reference_trajectory.h"
#include "devices/device_factory.h"
#include "ui/fit_job.h"
#include "ui/teacher_scene.h"

namespace hst::ui {

namespace {

constexpr double kCountdown_s = 3.0;       // 3-2-1 before a recording starts
constexpr double kLiveSample_s = 0.01;     // the live path is kept at 100 Hz
constexpr double kExpertPause_s = 1.0;     // between the scripted expert's demonstrations
constexpr double kExpertTimeout_s = 15.0;  // a performance that never starts recording is retried

const char* HealthName(dev::DeviceHealth h) {
  switch (h) {
    case dev::DeviceHealth::kClosed: return "closed";
    case dev::DeviceHealth::kOk: return "ok";
    case dev::DeviceHealth::kHoming: return "homing";
    case dev::DeviceHealth::kFault: return "fault";
  }
  return "closed";
}

// NN of a path ending in demo_NN.csv (1 when it has another form)
int DemoIndexOf(const std::string& path) {
  const std::string stem = std::filesystem::path(path).stem().string();
  if (stem.rfind("demo_", 0) != 0) return 1;
  return std::max(1, std::atoi(stem.c_str() + 5));
}

core::SkillTrainingOptions TrainingOptions(const FitSettings& f) {
  core::SkillTrainingOptions o;
  o.preprocessing.resample = f.resample;
  o.preprocessing.smooth = f.smooth;
  o.preprocessing.time = core::TimeNormalisation::kKeep;  // seconds: the reproduction runs in real time
  o.align_dtw = f.align_dtw;
  o.selection.all_strategies = true;  // the BIC curve and the direction estimate are always shown
  o.selection.lambda = f.lambda;
  switch (f.strategy) {
    case KStrategy::kAuto: o.selection.method = core::SelectionMethod::kAuto; break;
    case KStrategy::kDirection: o.selection.method = core::SelectionMethod::kDirection; break;
    case KStrategy::kBicSweep: o.selection.method = core::SelectionMethod::kBic; break;
    case KStrategy::kBicLambda: o.selection.method = core::SelectionMethod::kBicLambda; break;
    case KStrategy::kIncremental: o.selection.method = core::SelectionMethod::kIncremental; break;
    case KStrategy::kFixed: o.components = std::max(1, f.fixed_k); break;
  }
  return o;
}

}  // namespace

TeacherController::TeacherController() = default;
TeacherController::~TeacherController() {
  // the worker first (it holds no device), then the device (zero force on the way out)
  fit_.reset();
  device_.Disconnect();
}

void TeacherController::Post(AppState* state, std::string text, Severity severity) {
  state->status = {std::move(text), severity, state->time_s};
}

void TeacherController::Start(AppState* state) {
  started_ = true;
  TeacherState& t = state->teacher;
  if (!state->workspace_dir.empty()) {
    workspace_ = std::make_unique<core::Workspace>(state->workspace_dir);
    const core::WorkspaceInit init = workspace_->Initialise(state->assets_dir);
    t.workspace_problems = init.problems;
    t.skills = workspace_->SkillNames();
    if (!init.problems.empty()) Post(state, "Workspace: " + init.problems.front(), Severity::kWarning);
    else if (!init.copied_skills.empty())
      Post(state, "New workspace " + state->workspace_dir + ": copied " + std::to_string(init.copied_skills.size()) +
                      " example skills");
    // the skill asked for on the command line, else the first one
    std::string wanted = t.skill.name;
    if (std::find(t.skills.begin(), t.skills.end(), wanted) == t.skills.end())
      wanted = t.skills.empty() ? "" : t.skills.front();
    t.skill = {};
    if (!wanted.empty()) SelectSkill(wanted, state);
  }
  RefreshDeviceList(state);
  if (!state->start_device.empty()) ConnectDevice(state->start_device, state);
}

void TeacherController::RefreshDeviceList(AppState* state) {
  dev::DeviceFactoryOptions options;
  options.assets_dir = state->assets_dir;
  state->device.choices.clear();
  // templates like replay:<file> are not something to click; replaying a demonstration is offered
  // from the demo list (record-and-replay)
  for (const dev::DeviceListing& l : dev::ListDevices(options))
    if (l.spec.find('<') == std::string::npos) state->device.choices.push_back({l.spec, l.description, l.available, l.note});
}

void TeacherController::ConnectDevice(const std::string& spec, AppState* state) {
  DeviceView& d = state->device;
  DeviceSessionOptions options;
  options.assets_dir = state->assets_dir;
  options.realtime = state->realtime_devices;
  options.forces_enabled = state->forces_enabled;
  options.force_cap_N = d.force_cap_N;
  std::string error;
  if (!device_.Connect(spec, options, &error)) {
    d.error = error;
    d.connected = false;
    d.spec.clear();
    Post(state, "Could not connect " + spec + ": " + error, Severity::kError);
    UpdateDeviceView(state);
    return;
  }
  d.error.clear();
  d.spec = spec;
  d.name = device_.spec().name;
  d.connected = true;
  d.realtime = device_.realtime();
  d.mouse_hand = spec == "sim:mouse";
  d.scripted_expert = spec.rfind("sim:expert", 0) == 0;
  d.workspace_min_D_m = device_.spec().workspace_min_D_m;
  d.workspace_max_D_m = device_.spec().workspace_max_D_m;
  d.max_force_N = device_.spec().max_force_N;
  d.live_path_D_m.clear();
  d.live_t_s.clear();
  files_completed_ = 0;
  expert_index_ = 0;
  expert_saw_recording_ = false;
  state->teacher.expert_demos_pending = 0;
  ArmRecordButton(state);
  Post(state, "Connected: " + d.name + (device_.warning().empty() ? "" : " (" + device_.warning() + ")"));
  UpdateDeviceView(state);
}

void TeacherController::UpdateDeviceView(AppState* state) {
  DeviceView& d = state->device;
  if (!device_.connected()) {
    d.connected = false;
    d.health = "closed";
    d.recording = false;
    d.replaying = false;
    d.instructions = "Not connected: choose a device and press Connect.";
    return;
  }
  const dev::ServoSnapshot& s = device_.latest();
  d.health = HealthName(s.device.health);
  d.fault = s.safety.fault == dev::ServoFault::kNone
                ? ""
                : std::string(dev::ServoFaultName(s.safety.fault)) + ": " + s.safety.reason;
  d.forces_armed = s.safety.armed && s.safety.fault == dev::ServoFault::kNone;
  d.rate_Hz = s.stats.rate_Hz;
  d.period_error_p50_s = s.stats.period_error_p50_s;
  d.period_error_p99_s = s.stats.period_error_p99_s;
  d.period_error_max_s = s.stats.period_error_max_s;
  d.overruns = s.stats.overruns;
  d.p_D_m = s.device.p_D_m;
  d.f_D_N = s.f_cmd_D_N;
  d.force_limit_N = s.safety.limit_N;
  d.buttons = s.device.buttons;
  d.replaying = s.guidance.phase != core::GuidancePhase::kIdle;
  // the live path of the open recording, from every tick since the last frame
  for (const dev::ServoSnapshot& snap : device_.snapshots()) {
    if (!snap.recording) continue;
    if (!d.recording && d.live_path_D_m.empty()) recording_t0_s_ = snap.t_s;
    if (live_last_t_s_ < 0 || snap.t_s - live_last_t_s_ >= kLiveSample_s - 1e-9 || d.live_path_D_m.empty()) {
      d.live_path_D_m.push_back(snap.device.p_D_m);
      d.live_t_s.push_back(snap.t_s - recording_t0_s_);
      live_last_t_s_ = snap.t_s;
    }
  }
  if (s.recording && !d.recording) expert_saw_recording_ = true;
  d.recording = s.recording;
  d.recording_s = d.live_t_s.empty() ? 0.0 : d.live_t_s.back();

  if (s.device.health == dev::DeviceHealth::kHoming)
    d.instructions = "Homing: move the grip slowly out to its limits in every direction, then back to the "
                     "centre. Forces come on when the device is ready.";
  else if (s.device.health == dev::DeviceHealth::kFault)
    d.instructions = std::string("Device fault: ") + s.device.fault_reason + ". Disconnect, check the cable, connect again.";
  else if (!state->forces_enabled)
    d.instructions = "Forces are off (emergency force-off). Press \"Enable forces\" when it is safe.";
  else if (!d.fault.empty())
    d.instructions = "Forces are off: " + d.fault + ". Press \"Enable forces\" to clear it.";
  else if (d.mouse_hand)
    d.instructions = "Drag in the grip pad to move the simulated hand (wheel: toward or away from you).";
  else if (d.scripted_expert)
    d.instructions = "The scripted expert holds the grip: press Record and it demonstrates by itself.";
  else
    d.instructions = "Ready. Hold the grip's centre button to record, or press Record for a 3-2-1 countdown.";
}

void TeacherController::ArmRecordButton(AppState* state) {
  dev::Recorder* recorder = device_.recorder();
  if (!recorder || !workspace_ || state->teacher.skill.name.empty()) {
    if (recorder) recorder->DisarmButton();
    return;
  }
  try {
    const std::string next = workspace_->NextDemoPath(state->teacher.skill.name);
    recorder->ArmButton(workspace_->DemosDir(state->teacher.skill.name), DemoIndexOf(next));
  } catch (const core::InputError& e) {
    Post(state, std::string("Recording by the grip button is off: ") + e.what(), Severity::kWarning);
  }
}

void TeacherController::StartRecording(AppState* state) {
  if (!device_.connected()) return Post(state, "Connect a device first (Device screen, F3)", Severity::kWarning);
  if (!workspace_ || state->teacher.skill.name.empty())
    return Post(state, "Create or choose a skill first", Severity::kWarning);
  try {
    const std::string path = workspace_->NextDemoPath(state->teacher.skill.name);
    device_.recorder()->StartFile(path);
    state->device.live_path_D_m.clear();
    state->device.live_t_s.clear();
    live_last_t_s_ = -1.0;
    Post(state, "Recording " + std::filesystem::path(path).stem().string() + ": press Record (R) again to stop");
  } catch (const core::InputError& e) {
    Post(state, std::string("Cannot record: ") + e.what(), Severity::kError);
  }
}

void TeacherController::StopRecording(AppState*) {
  if (device_.recorder()) device_.recorder()->Stop();
}

void TeacherController::CollectRecordings(AppState* state) {
  dev::Recorder* recorder = device_.recorder();
  if (!recorder) return;
  const std::string error = recorder->TakeError();
  if (!error.empty()) Post(state, "Recording failed: " + error, Severity::kError);
  const int completed = recorder->counters().files_completed;
  if (completed == files_completed_) return;
  files_completed_ = completed;
  const std::string file = recorder->last_file();
  state->device.live_path_D_m.clear();
  state->device.live_t_s.clear();
  live_last_t_s_ = -1.0;
  if (state->teacher.expert_demos_pending > 0 && state->device.scripted_expert) {
    --state->teacher.expert_demos_pending;
    expert_idle_s_ = 0.0;
    expert_sent_ = false;
  }
  if (!workspace_ || state->teacher.skill.name.empty()) return;
  ReloadSkill(state, true);
  // the new demo is selected, so it stands out in the views at once
  const std::string stem = std::filesystem::path(file).stem().string();
  const auto& files = state->teacher.skill.files;
  for (std::size_t i = 0; i < files.size(); ++i)
    if (files[i].name == stem) {
      state->teacher.selected_demo = static_cast<int>(i);
      Post(state, "Recorded " + stem + " (" + std::to_string(files[i].samples) + " samples, " +
                      std::to_string(files[i].duration_s).substr(0, 4) + " s)");
    }
  ArmRecordButton(state);
}

void TeacherController::DriveExpert(AppState* state) {
  TeacherState& t = state->teacher;
  if (t.expert_demos_pending <= 0) {
    expert_sent_ = false;
    return;
  }
  if (!state->device.scripted_expert || !device_.connected() || t.skill.name.empty()) {
    t.expert_demos_pending = 0;
    expert_sent_ = false;
    return;
  }
  // one performance at a time: send it after a pause, then wait until CollectRecordings has its
  // file; a command the hand ignored (still resting) is sent again after a while
  if (expert_sent_) {
    if (!expert_saw_recording_ && expert_idle_s_ > kExpertTimeout_s) expert_sent_ = false;
    return;
  }
  if (expert_idle_s_ < kExpertPause_s) return;
  dev::OperatorCommand op;
  op.type = dev::OperatorCommandType::kPerform;
  op.index = expert_index_++;
  device_.Send(dev::ServoCommand::Operator(op));
  expert_sent_ = true;
  expert_saw_recording_ = false;
  expert_idle_s_ = 0.0;
}

void TeacherController::SelectSkill(const std::string& name, AppState* state) {
  TeacherState& t = state->teacher;
  fit_.reset();
  t.skill = {};
  t.skill.name = name;
  t.selected_demo = -1;
  t.fit = {};
  t.reproduction = {};
  ReloadSkill(state, false);
  ArmRecordButton(state);
}

void TeacherController::ReloadSkill(AppState* state, bool keep_model) {
  TeacherState& t = state->teacher;
  if (!workspace_ || t.skill.name.empty()) return;
  try {
    core::SkillContents c = workspace_->LoadSkill(t.skill.name);
    t.skill.demos = std::move(c.demos);
    t.skill.files = std::move(c.files);
    t.skill.notes = std::move(c.notes);
    t.skill.problems = std::move(c.problems);
    t.skill.discarded = workspace_->DiscardedDemos(t.skill.name);
    if (!keep_model) {
      t.skill.model = std::move(c.model);
      t.skill.model_on_disk = t.skill.model.has_value();
      t.reproduction = {};
      if (t.skill.model) t.reproduction = ReproduceSkill(*t.skill.model);
    }
    if (t.selected_demo >= t.skill.demos.demo_count()) t.selected_demo = t.skill.demos.demo_count() - 1;
    if (!t.skill.problems.empty())
      Post(state, std::to_string(t.skill.problems.size()) + " file(s) of " + t.skill.name + " skipped: " +
                      t.skill.problems.front(), Severity::kWarning);
  } catch (const core::InputError& e) {
    Post(state, e.what(), Severity::kError);
  }
}

void TeacherController::StartFit(AppState* state) {
  TeacherState& t = state->teacher;
  if (fit_) return;
  if (t.skill.demos.demo_count() < 2)
    return Post(state, "Record at least two demonstrations before fitting", Severity::kWarning);
  fit_ = std::make_unique<FitJob>(t.skill.demos, TrainingOptions(t.fit_settings));
  t.fit = {};
  t.fit.stage = FitStage::kRunning;
  t.fit.progress_text = "Preparing the demonstrations";
  Post(state, "Fitting " + t.skill.name + " (" + std::to_string(t.skill.demos.demo_count()) + " demonstrations)");
}

void TeacherController::CollectFit(AppState* state) {
  if (!fit_) return;
  FitView& f = state->teacher.fit;
  const FitProgress p = fit_->progress();
  f.progress_text = p.text;
  f.progress = p.fraction;
  if (!fit_->done()) return;
  FitOutcome outcome = fit_->Take();
  fit_.reset();
  f.seconds = outcome.seconds;
  f.progress = 1.0;
  if (outcome.cancelled) {
    f.stage = FitStage::kCancelled;
    f.message = "Cancelled; the previous model is kept";
    return Post(state, "Fit cancelled");
  }
  if (!outcome.result) {
    f.stage = FitStage::kFailed;
    f.message = outcome.error;
    return Post(state, "Fit failed: " + outcome.error, Severity::kError);
  }
  SkillView& skill = state->teacher.skill;
  skill.model = std::move(outcome.result->model);
  skill.model_on_disk = false;
  f.notes = outcome.result->notes;
  try {
    state->teacher.reproduction = ReproduceSkill(*skill.model);
  } catch (const core::InputError& e) {
    state->teacher.reproduction = {};
    f.notes.push_back(e.what());
  }
  f.stage = FitStage::kDone;
  f.message.clear();
  Post(state, "Fitted K = " + std::to_string(skill.model->K()) + " components; press Save model to keep it");
}

void TeacherController::BeforeFrame(double dt_s, AppState* state) {
  if (!started_) Start(state);
  device_.Advance(dt_s);
  UpdateDeviceView(state);
  CollectRecordings(state);
  TeacherState& t = state->teacher;
  if (t.countdown_s > 0.0) {
    t.countdown_s -= dt_s;
    if (t.countdown_s <= 1e-9) {
      t.countdown_s = 0.0;
      StartRecording(state);
    }
  }
  expert_idle_s_ += dt_s;
  DriveExpert(state);
  CollectFit(state);
}

void TeacherController::ApplyDemoIntents(const TeacherIntents& in, AppState* state) {
  TeacherState& t = state->teacher;
  const std::string& skill = t.skill.name;
  if (in.discard_demo) {
    workspace_->DiscardDemo(skill, *in.discard_demo);
    ReloadSkill(state, true);
    Post(state, "Moved " + *in.discard_demo + " to the trash (Undo brings it back)");
  }
  if (in.restore_demo) {
    workspace_->RestoreDemo(skill, *in.restore_demo);
    ReloadSkill(state, true);
    Post(state, "Restored " + *in.restore_demo);
  }
  if (in.rename_demo) {
    workspace_->RenameDemo(skill, in.rename_demo->first, in.rename_demo->second);
    ReloadSkill(state, true);
    Post(state, "Renamed " + in.rename_demo->first + " to " + in.rename_demo->second);
  }
  if (in.replay_demo) {
    const auto& files = t.skill.files;
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (files[i].name != *in.replay_demo) continue;
      const core::Demonstration& demo = t.skill.demos.demos[i];
      const Eigen::MatrixXd p = demo.values.leftCols(3);
      if (!device_.Replay(core::ReferenceTrajectory::FromSamples(demo.input, p)))
        return Post(state, "Connect a device to replay a demonstration", Severity::kWarning);
      Post(state, "Replaying " + files[i].name + " on the device: hold the grip lightly");
    }
  }
  if (in.save_model) {
    if (!t.skill.model) return Post(state, "Nothing to save: fit a model first", Severity::kWarning);
    workspace_->SaveModel(skill, *t.skill.model);
    t.skill.model_on_disk = true;
    // the skill's name, not the full path: the status line stays the same in every workspace
    Post(state, "Saved the model of " + skill + " (model.json, K = " + std::to_string(t.skill.model->K()) + ")");
  }
  if (in.save_notes) {
    workspace_->SaveNotes(skill, *in.save_notes);
    t.skill.notes = *in.save_notes;
    Post(state, "Notes saved");
  }
}

void TeacherController::Apply(const Intents& in, AppState* state) {
  // safety first: the force-off reaches the loop in this very frame
  if (in.force_off) device_.Send(dev::ServoCommand::Of(dev::ServoCommandType::kEmergencyStop));
  else if (in.enable_forces && state->forces_enabled) {
    device_.Send(dev::ServoCommand::Of(dev::ServoCommandType::kClearFault));
    device_.Send(dev::ServoCommand::Of(dev::ServoCommandType::kEnable));
  }
  const DeviceIntents& d = in.device;
  if (d.refresh) RefreshDeviceList(state);
  if (d.disconnect) {
    device_.Disconnect();
    state->device.spec.clear();
    state->teacher.countdown_s = 0.0;
    state->teacher.expert_demos_pending = 0;
    UpdateDeviceView(state);
    Post(state, "Disconnected");
  }
  if (d.connect) ConnectDevice(*d.connect, state);
  if (d.hand_target_D_m) {
    state->device.hand_target_D_m = *d.hand_target_D_m;
    device_.Send(dev::ServoCommand::HandTarget(*d.hand_target_D_m));
  }
  if (d.force_cap_N) {
    state->device.force_cap_N = std::clamp(*d.force_cap_N, 0.0, state->device.max_force_N);
    device_.Send(dev::ServoCommand::Value(dev::ServoCommandType::kSetUserForceCap, state->device.force_cap_N));
  }

  const TeacherIntents& t = in.teacher;
  TeacherState& ts = state->teacher;
  if (t.fit_settings) ts.fit_settings = *t.fit_settings;
  if (t.select_demo) ts.selected_demo = std::clamp(*t.select_demo, -1, ts.skill.demos.demo_count() - 1);
  if (t.cancel_fit && fit_) fit_->Cancel();
  if (!workspace_) {
    if (t.create_skill || t.select_skill || t.record || t.fit)
      Post(state, "No workspace folder: start with --workspace DIR", Severity::kWarning);
    return;
  }
  try {
    if (t.create_skill) {
      workspace_->CreateSkill(*t.create_skill);
      ts.skills = workspace_->SkillNames();
      SelectSkill(*t.create_skill, state);
      Post(state, "Created skill " + *t.create_skill + ": record a few demonstrations");
    }
    if (t.select_skill && *t.select_skill != ts.skill.name) SelectSkill(*t.select_skill, state);
    if (!ts.skill.name.empty()) ApplyDemoIntents(t, state);
    if (t.stop_recording && state->device.recording) StopRecording(state);
    if (t.record) {
      if (state->device.recording) StopRecording(state);
      else if (ts.countdown_s > 0.0) {
        ts.countdown_s = 0.0;
        Post(state, "Recording cancelled");
      } else if (state->device.scripted_expert && device_.connected() && !ts.skill.name.empty()) {
        ++ts.expert_demos_pending;
      } else if (!device_.connected()) {
        Post(state, "Connect a device first (Device screen, F3)", Severity::kWarning);
      } else if (ts.skill.name.empty()) {
        Post(state, "Create or choose a skill first", Severity::kWarning);
      } else {
        ts.countdown_s = kCountdown_s;
      }
    }
    if (t.expert_demos && *t.expert_demos > 0) {
      if (!state->device.scripted_expert || !device_.connected())
        Post(state, "Connect the scripted expert (sim:expert:<gesture>) to record hands-free", Severity::kWarning);
      else
        ts.expert_demos_pending += *t.expert_demos;
    }
    if (t.fit) StartFit(state);
  } catch (const core::InputError& e) {
    Post(state, e.what(), Severity::kError);
  }
}

}  // namespace hst::ui
