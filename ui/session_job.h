// One trainee session on a worker thread, so the UI keeps drawing while the device guides the
// hand: the SessionRunner (devices/session_runner.h) drives the device the app's DeviceSession
// lent it through RunStoredSession, which stores each trial as it ends. The UI thread polls
// progress(), takes the trail and the finished trials, and once done() reads the outcome.
//
// Two clocks, as the device session has:
//   real time  the runner's loop has its own 1 kHz thread; the worker sleeps between polls and
//              the UI never waits for it
//   lockstep   virtual time paced by the UI: the worker parks at each 10 ms poll until the UI has
//              granted that much loop time; Grant(dt), once a frame, returns when the worker has
//              used it (a few milliseconds of simulation), so a scripted session is deterministic
//              frame by frame and its screenshots repeat exactly
// Cancel() ends the trial in progress at the next poll (it is not stored; the session stays
// resumable); EmergencyStop() also trips the loop's force-off first. Forces are zero when the
// worker ends, whatever ended it.
#pragma once

#include <Eigen/Core>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/skill_model.h"
#include "core/trainee_session.h"
#include "devices/haptic_device.h"
#include "devices/session_runner.h"
#include "ui/trainee_state.h"

namespace hst::ui {

// clang-format off
struct SessionJobSetup {
  std::string workspace_root;                // TraineeStore's root
  core::SessionRecord session;               // created or loaded; trials from next_trial() run
  core::SkillModel model;                    // the session's own copy of the model
  dev::SessionRunnerOptions runner;          // virtual_time = lockstep
};

struct SessionJobProgress {
  int trial = 0;                             // 0-based trial in progress
  LiveStage stage = LiveStage::kPreparing;
  double countdown_left_s = 0.0;
  double progress = 0.0;                     // 0..1 through the movement
  double t_s = 0.0;                          // the runner's loop time, s
  Eigen::Vector3d p_D_m = Eigen::Vector3d::Zero();
};

struct SessionJobOutcome {
  std::string error;                         // why it stopped early, empty when the plan ran out
  bool cancelled = false;                    // stopped by Cancel or EmergencyStop
  bool complete = false;                     // every planned trial stored
};
// clang-format on

class SessionJob {
 public:
  // starts the worker at once; the device must stay open until the job is destroyed
  SessionJob(dev::HapticDevice& device, SessionJobSetup setup);
  ~SessionJob();  // cancels and joins
  SessionJob(const SessionJob&) = delete;
  SessionJob& operator=(const SessionJob&) = delete;

  void Cancel();
  void EmergencyStop();
  // lockstep only: allow dt_s more loop time and wait until the worker has used it or ended
  void Grant(double dt_s);
  bool lockstep() const { return lockstep_; }

  bool done() const;
  SessionJobProgress progress() const;
  // grip positions of the movement since the last call (100 Hz), and trials stored since then
  std::vector<Eigen::Vector3d> TakeTrail();
  std::vector<core::TrialRecord> TakeTrials();
  // once done()
  SessionJobOutcome outcome() const;

 private:
  void Run(SessionJobSetup setup);
  bool OnProgress(const dev::TrialProgress& p, dev::SessionRunner& runner);

  dev::HapticDevice& device_;
  const bool lockstep_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  // under mutex_
  bool cancel_ = false;
  bool estop_ = false, estop_sent_ = false;
  bool done_ = false;
  bool parked_ = false;                      // the worker waits for loop time
  double parked_t_s_ = 0.0;                  // ... to reach this loop time
  double granted_s_ = 0.0;                   // loop time the UI has allowed
  SessionJobProgress progress_;
  std::vector<Eigen::Vector3d> trail_;
  std::vector<core::TrialRecord> trials_;
  SessionJobOutcome outcome_;
  std::thread worker_;
};

}  // namespace hst::ui
