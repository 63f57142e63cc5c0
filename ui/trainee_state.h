// What trainee mode knows (part of AppState) and what its panels may ask for (part of Intents).
// Plain data only: ui/trainee_controller.h owns the trainee store, the skill lookup and the
// session worker, and turns intents into changes of this state.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/demo_set.h"
#include "core/skill_model.h"
#include "core/trainee_history.h"
#include "core/trainee_session.h"
#include "ui/teacher_state.h"

namespace hst::ui {

// clang-format off
// the skill the trainee practises, as LocateSkill found it
struct TraineeSkillView {
  std::string name;                          // empty = none picked
  std::optional<core::SkillModel> model;     // what the trials are scored against
  int demos = 0;                             // demonstrations the model was fitted to
  std::string source;                        // the file the model or the demos came from
  std::string note;                          // "fitted from demos.csv (no model.json yet)", ...
  ReproductionView reproduction;             // GMR mean and covariance over the input, for the preview
  std::string error;                         // why the skill could not be loaded
};

// what the next session will be
struct SessionSettings {
  core::SessionPhase phase = core::SessionPhase::kTraining;
  core::SessionCondition condition = core::SessionCondition::kEyesOpen;
  int trials = 5;                            // 1..50
  int countdown_s = 3;                       // hold at the start (training) / wait (playback), 1..10 s
  core::ScheduleKind schedule = core::ScheduleKind::kConstant;
  double gain = 1.0;                         // constant: force multiplier
  double fade_first = 1.0;                   // fading: gain of the first trial
  double fade_last = 0.2;                    // fading: gain of the last trial
  double assist_inside_sigma = 1.0;          // assist-as-needed: no help inside this tube (sigma)
  double assist_outside_sigma = 3.0;         // full help from this distance (sigma)
  bool operator==(const SessionSettings&) const = default;
};

enum class RunStage { kIdle, kRunning, kDone, kFailed, kCancelled };

// where the trial in progress is (devices/session_runner.h's TrialStage, as the UI shows it)
enum class LiveStage { kPreparing, kMovingToStart, kCountdown, kGuiding, kReleasing, kWaiting, kAttempt, kDone };

// one finished trial of the session on screen: its record and the recorded path
struct TrialResult {
  core::TrialRecord record;
  core::Demonstration trajectory;            // t from 0 (s), x, y, z (m)
};

struct SessionRunView {
  RunStage stage = RunStage::kIdle;
  std::string session_id;                    // the session on screen (running or last run)
  core::SessionPlan plan;                    // its plan
  int trial = 0;                             // 0-based trial in progress (or next)
  LiveStage live = LiveStage::kPreparing;
  double countdown_left_s = 0.0;             // during kCountdown
  double progress = 0.0;                     // 0..1 through the movement
  Eigen::Vector3d p_D_m = Eigen::Vector3d::Zero();  // the grip, m
  std::vector<Eigen::Vector3d> live_path_D_m;  // this trial's grip path at 100 Hz, m
  std::vector<TrialResult> results;          // this session's stored trials, in order
  std::string message;                       // why it failed or stopped; empty when it did not
  int cues = 0;                              // start/stop cues given (a host may beep on each)
  bool cue_go = false;                       // the last cue was "go" (false: "stop")
};

// the picked trainee's history with the picked skill
struct TraineeHistoryView {
  core::TraineeHistory history;              // rows of this skill only; problems of every session
  std::vector<core::ConditionComparison> comparisons;
  std::string exported_csv;                  // path of the last CSV export, empty = none yet
  std::string exported_png;                  // path of the last PNG export of the charts
};

struct TraineeState {
  std::vector<std::string> trainees;         // profiles in the workspace, sorted
  std::string trainee;                       // the picked one, empty = none
  std::vector<std::string> skills;           // workspace skills, then bundled ones
  TraineeSkillView skill;
  SessionSettings settings;
  std::string resumable;                     // id of an unfinished session of this kind, empty = none
  SessionRunView run;
  TraineeHistoryView history;
  std::vector<std::string> problems;         // unreadable profiles
};

struct TraineeIntents {
  std::optional<std::string> create_trainee;
  std::optional<std::string> select_trainee;
  std::optional<std::string> select_skill;
  std::optional<SessionSettings> settings;
  bool start = false;                        // a new session with the settings
  bool resume = false;                       // continue `resumable`
  bool cancel = false;                       // stop the trial in progress (not stored)
  bool export_csv = false;                   // the history as CSV into the workspace
  bool export_png = false;                   // the history charts as PNG into the workspace
};
// clang-format on

void MergeInto(TraineeIntents* into, const TraineeIntents& other);

// "idle", "running", "done", "failed", "cancelled"
const char* RunStageName(RunStage s);
// "preparing", "moving-to-start", "countdown", "guiding", "releasing", "waiting", "attempt", "done"
const char* LiveStageName(LiveStage s);
// the session's plan from the settings (schedule and gains) for `skill`
core::SessionPlan PlanFromSettings(const SessionSettings& settings, const std::string& skill);
// the view is blanked: an eyes-closed session is running
bool EyesClosedBlanking(const TraineeState& t);

// one named value of trainee mode as text, for script assertions (`expect state trainee.trials 3`)
std::optional<std::string> TraineeStateValue(const TraineeState& t, std::string_view key);
std::vector<std::string> TraineeStateKeys();

}  // namespace hst::ui
