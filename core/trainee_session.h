// Trainee sessions as plain values: the plan (skill, condition, phase, trials, guidance schedule),
// one record per trial (the paper's score and the similarities), and a trainee's profile. The
// files that hold them are core/trainee_store.h's business; running them is devices/'s.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/guidance.h"
#include "core/scoring.h"

namespace hst::core {

// eyes-open: the trainee sees the target path and the grip; eyes-closed: the view is blanked and
// the hand alone learns (the paper's two conditions, Sec. IV.C)
enum class SessionCondition { kEyesOpen, kEyesClosed };
// training: the device guides the hand along the reproduction; playback: the trainee performs
// alone (no force but the workspace walls)
enum class SessionPhase { kTraining, kPlayback };
// how the guidance force changes over a training session's trials
enum class ScheduleKind {
  kConstant,        // the same gain every trial (the paper)
  kFading,          // gain falling linearly over the trials (FadingSchedule)
  kAssistAsNeeded,  // force only outside the GMR tube (AssistAsNeeded)
};

const char* SessionConditionName(SessionCondition c);  // "eyes-open" | "eyes-closed"
const char* SessionPhaseName(SessionPhase p);          // "training" | "playback"
const char* ScheduleKindName(ScheduleKind k);          // "constant" | "fading" | "assist-as-needed"
// parse what a user typed; throws InputError naming the accepted values
SessionCondition ParseSessionCondition(const std::string& name);
SessionPhase ParseSessionPhase(const std::string& name);
ScheduleKind ParseScheduleKind(const std::string& name);

// clang-format off
struct GuidanceSchedule {
  ScheduleKind kind = ScheduleKind::kConstant;
  double gain = 1.0;                     // constant: force multiplier of every trial
  FadingSchedule fading;                 // fading: first_gain .. last_gain over fading.trials
  AssistAsNeeded assist;                 // assist-as-needed: the tube (enabled is set by kind)

  // the guidance settings of training trial `trial` (0-based): gain and assist
  GuidanceOptions OptionsForTrial(int trial, const GuidanceOptions& base = {}) const;
};

struct SessionPlan {
  std::string skill;                     // skill name (the workspace's skills/<skill>/)
  SessionCondition condition = SessionCondition::kEyesOpen;
  SessionPhase phase = SessionPhase::kTraining;
  int trials = 5;                        // trials planned, >= 1
  GuidanceSchedule schedule;             // training only
  std::string device;                    // device string the session runs on (for the record)
};

struct TrialRecord {
  int index = 0;                         // 0-based trial number within the session
  std::string finished_utc;              // ISO 8601, when the trial was stored
  double gain = 0.0;                     // guidance force multiplier (0 in playback)
  bool assist = false;                   // assist-as-needed was on
  TrialScore score;                      // the paper's log-likelihood and the similarities
  std::optional<double> expected_loglik_mean;  // the teacher's demos' score (the target line)
  std::optional<double> guidance_error_m;      // training: RMS set-point to grip over the follow phase
  int samples = 0;                       // rows of the stored trajectory
  std::string samples_file;              // the trajectory CSV, relative to the session folder
};

struct SessionRecord {
  std::string id;                        // folder name under trainees/<name>/sessions/
  std::string trainee;
  SessionPlan plan;
  std::string started_utc;
  bool complete = false;                 // every planned trial stored, or finished by the user
  std::vector<TrialRecord> trials;       // stored trials, by index
  std::vector<std::string> problems;     // trial files that could not be read (skipped), one
                                         // message each naming the file

  int next_trial() const { return trials.empty() ? 0 : trials.back().index + 1; }
  bool resumable() const { return !complete && next_trial() < plan.trials; }
};

struct TraineeProfile {
  std::string name;                      // folder name under trainees/
  std::string created_utc;
  std::string notes;                     // free text (hand used, experience, ...)
};
// clang-format on

// the current UTC time as "2026-12-13T23:59:59Z"
std::string UtcNow();

}  // namespace hst::core
