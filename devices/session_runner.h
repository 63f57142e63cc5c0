// Running a trainee's trials on a haptic device through the servo loop (the paper's Sec. IV.C):
//
//   training trial  the device moves the grip to the path's start, holds it there through a
//                   countdown, then guides the hand along the skill's GMR reproduction with the
//                   PID at the demonstrated speed and releases; the grip's path during the guided
//                   movement is recorded and scored
//   playback trial  no force but the workspace walls: after a countdown the trainee performs the
//                   skill alone, holding the grip's centre button from start to end (a simulated
//                   novice is asked to perform and presses it itself); recorded and scored
//
// Simulated devices run in virtual time (the loop is stepped on the calling thread: fast and
// deterministic), real devices in real time (the loop's own 1 kHz thread; the caller polls).
// A device fault, a cancel from the progress callback or a missing attempt end the trial without
// a score (TrialRun::ok false, error says why); forces are always dropped at the end.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/demo_set.h"
#include "core/guidance.h"
#include "core/reference_trajectory.h"
#include "core/scoring.h"
#include "core/skill_model.h"
#include "core/trainee_session.h"
#include "core/trainee_store.h"
#include "devices/servo_loop.h"

namespace hst::dev {

// clang-format off
struct SessionRunnerOptions {
  bool virtual_time = true;              // step the loop here (simulated devices) or run it in real time
  core::GuidanceOptions guidance;        // PID gains, time scale, approach; gain and assist come per trial
  double countdown_s = 3.0;              // hold at the start (training) / wait (playback) before moving
  double sample_rate_Hz = 100.0;         // rate of the stored trajectory (scores use these samples)
  std::uint32_t attempt_button = 0x4;    // playback: the grip button held during an attempt (centre)
  double attempt_start_timeout_s = 30.0; // playback: how long to wait for the button
  double attempt_max_s = 0.0;            // playback: longest attempt; 0 = 3 x the skill's duration + 5 s
  ServoConfig servo;                     // the loop's safety limits, walls and rate
};

enum class TrialStage {
  kMovingToStart,                        // training: the device takes the grip to the start
  kCountdown,                            // 3-2-1 before the movement
  kGuiding,                              // training: guided along the reproduction
  kReleasing,                            // training: the force fades out
  kWaitingForAttempt,                    // playback: waiting for the centre button
  kAttempt,                              // playback: the trainee performs
  kDone,
};

struct TrialProgress {
  TrialStage stage = TrialStage::kMovingToStart;
  double countdown_left_s = 0.0;         // during kCountdown
  double progress = 0.0;                 // 0..1 through the movement (guided: of the reference)
  double t_s = 0.0;                      // loop time, s
  Eigen::Vector3d p_D_m = Eigen::Vector3d::Zero();  // grip position, m
  Eigen::Vector3d f_D_N = Eigen::Vector3d::Zero();  // force sent, N
};

struct TrialRun {
  bool ok = false;                       // recorded and scored
  std::string error;                     // why not (fault, cancelled, no attempt)
  core::Demonstration trajectory;        // t from 0 (s), x, y, z (m) at sample_rate_Hz
  core::TrialScore score;
  std::optional<double> guidance_error_m;  // training: RMS set-point to grip over the follow phase
  double gain = 0.0;                     // force multiplier used (0 in playback)
  bool assist = false;
};
// clang-format on

// return false to cancel the trial
using TrialProgressFn = std::function<bool(const TrialProgress&)>;

const char* TrialStageName(TrialStage stage);  // "moving-to-start", "countdown", ...

// the guidance path of a skill: the GMR mean (with its covariance tube) over the training input
// range, on the demonstrated clock (the model's expected duration when the input is a step index
// or normalised time). Throws InputError when the model is not t -> x, y, z or lacks a duration.
core::ReferenceTrajectory SkillReference(const core::SkillModel& model);

class SessionRunner {
 public:
  // the device must be open and outlive the runner
  SessionRunner(HapticDevice& device, const core::SkillModel& model, const SessionRunnerOptions& options);
  ~SessionRunner();
  SessionRunner(const SessionRunner&) = delete;
  SessionRunner& operator=(const SessionRunner&) = delete;

  // tell a simulated trainee whether its eyes are open (real devices ignore it)
  void SetCondition(core::SessionCondition condition);
  TrialRun RunTraining(const core::GuidanceOptions& trial, const TrialProgressFn& progress = {});
  TrialRun RunPlayback(int attempt, const TrialProgressFn& progress = {});

  const core::ReferenceTrajectory& reference() const { return reference_; }
  const core::SkillModel& model() const { return model_; }
  const SessionRunnerOptions& options() const { return options_; }
  ServoLoop& loop() { return *loop_; }

 private:
  // advance the loop about `seconds` and append the snapshots of that span to *out
  void Advance(double seconds, std::vector<ServoSnapshot>* out);
  TrialRun Finish(TrialRun run, const std::vector<Eigen::Vector4d>& samples) const;

  HapticDevice& device_;
  core::SkillModel model_;
  SessionRunnerOptions options_;
  core::ReferenceTrajectory reference_;
  std::unique_ptr<ServoLoop> loop_;
};

// run the remaining trials of a stored session on the runner, storing each as it finishes (a
// crash loses at most the trial in progress); stops early when on_trial returns false or a trial
// fails (the error is returned; empty when every planned trial ran). Marks the session complete
// when its plan is done. on_trial sees each stored record.
std::string RunStoredSession(core::TraineeStore& store, core::SessionRecord* session, SessionRunner& runner,
                             const std::function<bool(const core::TrialRecord&)>& on_trial = {},
                             const TrialProgressFn& progress = {});

}  // namespace hst::dev
