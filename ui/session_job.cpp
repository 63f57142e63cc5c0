#include "ui/session_job.h"

#include <exception>
#include <utility>

#include "core/error.h"
#include "core/trainee_store.h"

namespace hst::ui {

namespace {

LiveStage StageOf(dev::TrialStage s) {
  switch (s) {
    case dev::TrialStage::kMovingToStart: return LiveStage::kMovingToStart;
    case dev::TrialStage::kCountdown: return LiveStage::kCountdown;
    case dev::TrialStage::kGuiding: return LiveStage::kGuiding;
    case dev::TrialStage::kReleasing: return LiveStage::kReleasing;
    case dev::TrialStage::kWaitingForAttempt: return LiveStage::kWaiting;
    case dev::TrialStage::kAttempt: return LiveStage::kAttempt;
    case dev::TrialStage::kDone: return LiveStage::kDone;
  }
  return LiveStage::kPreparing;
}

}  // namespace

SessionJob::SessionJob(dev::HapticDevice& device, SessionJobSetup setup)
    : device_(device), lockstep_(setup.runner.virtual_time) {
  progress_.trial = setup.session.next_trial();
  worker_ = std::thread([this, s = std::move(setup)]() mutable { Run(std::move(s)); });
}

SessionJob::~SessionJob() {
  Cancel();
  if (worker_.joinable()) worker_.join();
}

void SessionJob::Cancel() {
  std::lock_guard<std::mutex> lock(mutex_);
  cancel_ = true;
  wake_.notify_all();
}

void SessionJob::EmergencyStop() {
  std::lock_guard<std::mutex> lock(mutex_);
  estop_ = true;
  cancel_ = true;
  wake_.notify_all();
}

void SessionJob::Grant(double dt_s) {
  if (!lockstep_) return;
  std::unique_lock<std::mutex> lock(mutex_);
  granted_s_ += dt_s;
  wake_.notify_all();
  wake_.wait(lock, [&] { return done_ || (parked_ && parked_t_s_ > granted_s_); });
}

bool SessionJob::done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_;
}

SessionJobProgress SessionJob::progress() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return progress_;
}

std::vector<Eigen::Vector3d> SessionJob::TakeTrail() {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(trail_, {});
}

std::vector<core::TrialRecord> SessionJob::TakeTrials() {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(trials_, {});
}

SessionJobOutcome SessionJob::outcome() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outcome_;
}

bool SessionJob::OnProgress(const dev::TrialProgress& p, dev::SessionRunner& runner) {
  std::unique_lock<std::mutex> lock(mutex_);
  progress_.stage = StageOf(p.stage);
  progress_.countdown_left_s = p.countdown_left_s;
  progress_.progress = p.progress;
  progress_.t_s = p.t_s;
  progress_.p_D_m = p.p_D_m;
  // the path the hand takes while it performs (the runner polls every 10 ms: 100 Hz)
  if (p.stage == dev::TrialStage::kGuiding || p.stage == dev::TrialStage::kAttempt) trail_.push_back(p.p_D_m);
  if (lockstep_ && !cancel_ && granted_s_ < p.t_s) {
    parked_ = true;
    parked_t_s_ = p.t_s;
    wake_.notify_all();
    wake_.wait(lock, [&] { return cancel_ || granted_s_ >= p.t_s; });
    parked_ = false;
  }
  // the runner's loop takes commands from this thread only: the force-off is sent from here
  if (estop_ && !estop_sent_) {
    runner.loop().Send(dev::ServoCommand::Of(dev::ServoCommandType::kEmergencyStop));
    estop_sent_ = true;
  }
  return !cancel_;
}

void SessionJob::Run(SessionJobSetup setup) {
  SessionJobOutcome outcome;
  try {
    core::TraineeStore store(setup.workspace_root);
    dev::SessionRunner runner(device_, setup.model, setup.runner);
    const auto on_trial = [this](const core::TrialRecord& record) {
      std::lock_guard<std::mutex> lock(mutex_);
      trials_.push_back(record);
      progress_.trial = record.index + 1;
      progress_.stage = LiveStage::kPreparing;
      return !cancel_;
    };
    const auto on_progress = [this, &runner](const dev::TrialProgress& p) { return OnProgress(p, runner); };
    outcome.error = dev::RunStoredSession(store, &setup.session, runner, on_trial, on_progress);
    outcome.complete = setup.session.complete;
  } catch (const core::InputError& e) {
    outcome.error = e.what();
  } catch (const std::exception& e) {
    // the worker must never take the app down; the UI shows this as a failed session
    outcome.error = std::string("internal error: ") + e.what();
  }
  // the runner's loop in virtual time has no thread whose exit writes zero force: write it here
  device_.WriteForce(Eigen::Vector3d::Zero());
  std::lock_guard<std::mutex> lock(mutex_);
  outcome.cancelled = cancel_ && !outcome.complete;
  if (outcome.cancelled && outcome.error.empty()) outcome.error = "cancelled";
  outcome_ = std::move(outcome);
  done_ = true;
  wake_.notify_all();
}

}  // namespace hst::ui
