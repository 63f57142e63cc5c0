#include "devices/session_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "core/error.h"
#include "core/gmr_reference.h"

namespace hst::dev {

namespace {

constexpr double kPollPeriod_s = 0.01;  // how often the caller looks at the loop
constexpr double kSettleAfterAttempt_s = 0.3;

// keeps every sample at least 1/rate after the previous one kept (the first always)
class Decimator {
 public:
  explicit Decimator(double rate_Hz) : period_s_(rate_Hz > 0 ? 1.0 / rate_Hz : 0.0) {}
  void Offer(double t_s, const Eigen::Vector3d& p, std::vector<Eigen::Vector4d>* out) {
    last_ = Eigen::Vector4d(t_s, p.x(), p.y(), p.z());
    pending_ = true;
    if (!out->empty() && t_s - (*out).back()[0] < period_s_ - 1e-9) return;
    out->push_back(last_);
    pending_ = false;
  }
  // the last sample offered, so a trajectory ends where the movement ended
  void Close(std::vector<Eigen::Vector4d>* out) {
    if (pending_) out->push_back(last_);
    pending_ = false;
  }

 private:
  double period_s_;
  Eigen::Vector4d last_ = Eigen::Vector4d::Zero();
  bool pending_ = false;
};

TrialProgress ProgressOf(const ServoSnapshot& s, TrialStage stage) {
  TrialProgress p;
  p.stage = stage;
  p.t_s = s.t_s;
  p.p_D_m = s.device.p_D_m;
  p.f_D_N = s.f_cmd_D_N;
  return p;
}

std::string FaultText(const ServoSnapshot& s) {
  return std::string("the device faulted (") + ServoFaultName(s.safety.fault) + "): " + s.safety.reason;
}

}  // namespace

const char* TrialStageName(TrialStage stage) {
  switch (stage) {
    case TrialStage::kMovingToStart: return "moving-to-start";
    case TrialStage::kCountdown: return "countdown";
    case TrialStage::kGuiding: return "guiding";
    case TrialStage::kReleasing: return "releasing";
    case TrialStage::kWaitingForAttempt: return "waiting-for-attempt";
    case TrialStage::kAttempt: return "attempt";
    case TrialStage::kDone: return "done";
  }
  return "done";
}

core::ReferenceTrajectory SkillReference(const core::SkillModel& model) {
  if (model.D() != 4)
    throw core::InputError("the skill's model has " + std::to_string(model.D()) +
                           " columns; guidance needs t, x, y, z (4 columns)");
  const core::InputRange range = core::DefaultInputRange(model);
  core::GmrReferenceOptions options;
  const double span = range.max - range.min;
  if (model.preprocessing.time != core::TimeNormalisation::kKeep) {
    // a step index or normalised time: the demos' mean duration sets the clock
    if (!model.expected_duration || *model.expected_duration <= 0)
      throw core::InputError("the skill's model has no expected_duration, so the guidance speed is unknown (refit it)");
    options.seconds_per_input = *model.expected_duration / span;
  }
  return core::ReferenceFromGmr(model.gmm, range.min, range.max, options);
}

SessionRunner::SessionRunner(HapticDevice& device, const core::SkillModel& model, const SessionRunnerOptions& options)
    : device_(device), model_(model), options_(options), reference_(SkillReference(model)) {
  loop_ = std::make_unique<ServoLoop>(device_, options_.servo);
  loop_->SetTrajectory(reference_);
  if (!options_.virtual_time) {
    std::string error;
    if (!loop_->Start(&error)) throw std::runtime_error("cannot start the servo loop: " + error);
  }
}

SessionRunner::~SessionRunner() { loop_->Stop(); }

void SessionRunner::Advance(double seconds, std::vector<ServoSnapshot>* out) {
  if (options_.virtual_time) {
    const int ticks = std::max(1, static_cast<int>(std::lround(seconds / options_.servo.period_s)));
    for (int i = 0; i < ticks; ++i) loop_->Step(options_.servo.period_s);
  } else {
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  }
  loop_->DrainSnapshots(out);
}

void SessionRunner::SetCondition(core::SessionCondition condition) {
  OperatorCommand op;
  op.type = OperatorCommandType::kSetCondition;
  op.eyes_open = condition == core::SessionCondition::kEyesOpen;
  loop_->Send(ServoCommand::Operator(op));
  std::vector<ServoSnapshot> ignored;
  Advance(kPollPeriod_s, &ignored);
}

TrialRun SessionRunner::Finish(TrialRun run, const std::vector<Eigen::Vector4d>& samples) const {
  if (!run.error.empty()) return run;
  if (samples.size() < 2) {
    run.error = "the movement was too short to score (" + std::to_string(samples.size()) + " samples)";
    return run;
  }
  const double t0 = samples.front()[0];
  run.trajectory.input.resize(static_cast<Eigen::Index>(samples.size()));
  run.trajectory.values.resize(static_cast<Eigen::Index>(samples.size()), 3);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    run.trajectory.input[k] = samples[i][0] - t0;
    run.trajectory.values.row(k) = samples[i].tail<3>().transpose();
  }
  try {
    run.score = core::ScoreTrial(model_, run.trajectory);
    run.ok = true;
  } catch (const core::InputError& e) {
    run.error = std::string("the trial could not be scored: ") + e.what();
  }
  return run;
}

TrialRun SessionRunner::RunTraining(const core::GuidanceOptions& trial, const TrialProgressFn& progress) {
  TrialRun run;
  run.gain = trial.gain;
  run.assist = trial.assist.enabled;
  core::GuidanceOptions options = trial;
  options.settle_s = std::max(trial.settle_s, options_.countdown_s);
  loop_->Send(ServoCommand::Of(ServoCommandType::kEnable));
  loop_->Send(ServoCommand::StartGuidance(options));

  const double limit_s = loop_->time_s() + 30.0 + options.settle_s + options.release_s +
                         2.0 * reference_.duration_s() * options.time_scale;
  std::vector<ServoSnapshot> snaps;
  std::vector<Eigen::Vector4d> samples;
  Decimator decimator(options_.sample_rate_Hz);
  bool started = false, finished = false;
  double settle_start_s = -1.0;
  while (!finished) {
    snaps.clear();
    Advance(kPollPeriod_s, &snaps);
    for (const ServoSnapshot& s : snaps) {
      const core::GuidancePhase phase = s.guidance.phase;
      if (s.safety.fault != ServoFault::kNone) {
        run.error = FaultText(s);
        finished = true;
        break;
      }
      if (phase != core::GuidancePhase::kIdle && phase != core::GuidancePhase::kDone) started = true;
      if (phase == core::GuidancePhase::kFollow) {
        decimator.Offer(s.t_s, s.device.p_D_m, &samples);
        run.guidance_error_m = s.guidance.follow_rms_error_m;
      }
      if (phase == core::GuidancePhase::kSettle && settle_start_s < 0) settle_start_s = s.t_s;
      if (started && (phase == core::GuidancePhase::kDone || phase == core::GuidancePhase::kIdle)) finished = true;
    }
    if (!snaps.empty() && progress) {
      const ServoSnapshot& s = snaps.back();
      TrialStage stage = TrialStage::kMovingToStart;
      switch (s.guidance.phase) {
        case core::GuidancePhase::kSettle: stage = TrialStage::kCountdown; break;
        case core::GuidancePhase::kFollow: stage = TrialStage::kGuiding; break;
        case core::GuidancePhase::kRelease: stage = TrialStage::kReleasing; break;
        case core::GuidancePhase::kDone: stage = TrialStage::kDone; break;
        default: break;
      }
      TrialProgress p = ProgressOf(s, stage);
      p.progress = s.guidance.progress;
      if (stage == TrialStage::kCountdown) p.countdown_left_s = std::max(0.0, options.settle_s - (s.t_s - settle_start_s));
      if (!progress(p)) {
        loop_->Send(ServoCommand::Of(ServoCommandType::kStopGuidance));
        run.error = "cancelled";
        finished = true;
      }
    }
    if (!finished && loop_->time_s() > limit_s) {
      run.error = "the guided movement did not finish in time";
      finished = true;
    }
  }
  decimator.Close(&samples);
  // leave the grip free and let the release finish before anything else happens
  snaps.clear();
  Advance(kSettleAfterAttempt_s, &snaps);
  return Finish(std::move(run), samples);
}

TrialRun SessionRunner::RunPlayback(int attempt, const TrialProgressFn& progress) {
  TrialRun run;
  std::vector<ServoSnapshot> snaps;
  auto report = [&](TrialStage stage, double countdown_left_s) {
    if (!progress || snaps.empty()) return true;
    TrialProgress p = ProgressOf(snaps.back(), stage);
    p.countdown_left_s = countdown_left_s;
    return progress(p);
  };
  auto faulted = [&]() {
    for (const ServoSnapshot& s : snaps)
      if (s.safety.fault != ServoFault::kNone) {
        run.error = FaultText(s);
        return true;
      }
    return false;
  };

  // countdown: nothing but the walls holds the hand
  for (double left = options_.countdown_s; left > 0; left -= kPollPeriod_s) {
    snaps.clear();
    Advance(kPollPeriod_s, &snaps);
    if (faulted()) return run;
    if (!report(TrialStage::kCountdown, left)) {
      run.error = "cancelled";
      return run;
    }
  }
  OperatorCommand perform;
  perform.type = OperatorCommandType::kPerform;
  perform.index = attempt;
  loop_->Send(ServoCommand::Operator(perform));

  const double expected_s = model_.expected_duration.value_or(reference_.duration_s());
  const double max_s = options_.attempt_max_s > 0 ? options_.attempt_max_s : 3.0 * expected_s + 5.0;
  const double wait_until_s = loop_->time_s() + options_.attempt_start_timeout_s;
  std::vector<Eigen::Vector4d> samples;
  Decimator decimator(options_.sample_rate_Hz);
  bool down = false, ended = false;
  double began_s = 0.0;
  while (!ended) {
    snaps.clear();
    Advance(kPollPeriod_s, &snaps);
    if (faulted()) return run;
    for (const ServoSnapshot& s : snaps) {
      const bool pressed = (s.device.buttons & options_.attempt_button) != 0;
      if (pressed && !down) began_s = s.t_s;
      if (pressed) decimator.Offer(s.t_s, s.device.p_D_m, &samples);
      if (down && !pressed) {
        ended = true;
        break;
      }
      down = pressed;
    }
    const double now = loop_->time_s();
    if (!down && samples.empty() && now > wait_until_s) {
      run.error = "no attempt: the grip's centre button was not pressed within " +
                  std::to_string(static_cast<int>(options_.attempt_start_timeout_s)) + " s";
      return run;
    }
    if (down && now - began_s > max_s) ended = true;  // an attempt that never ends is cut
    if (!report(down ? TrialStage::kAttempt : TrialStage::kWaitingForAttempt, 0.0)) {
      run.error = "cancelled";
      return run;
    }
  }
  decimator.Close(&samples);
  snaps.clear();
  Advance(kSettleAfterAttempt_s, &snaps);
  return Finish(std::move(run), samples);
}

std::string RunStoredSession(core::TraineeStore& store, core::SessionRecord* session, SessionRunner& runner,
                             const std::function<bool(const core::TrialRecord&)>& on_trial,
                             const TrialProgressFn& progress) {
  const core::SessionPlan& plan = session->plan;
  runner.SetCondition(plan.condition);
  for (int index = session->next_trial(); index < plan.trials; ++index) {
    const TrialRun run = plan.phase == core::SessionPhase::kTraining
                             ? runner.RunTraining(plan.schedule.OptionsForTrial(index, runner.options().guidance), progress)
                             : runner.RunPlayback(index, progress);
    if (!run.ok) return "trial " + std::to_string(index + 1) + ": " + run.error;
    core::TrialRecord record;
    record.index = index;
    record.finished_utc = core::UtcNow();
    record.gain = run.gain;
    record.assist = run.assist;
    record.score = run.score;
    record.expected_loglik_mean = runner.model().expected_loglik_mean;
    record.guidance_error_m = run.guidance_error_m;
    session->trials.push_back(store.AppendTrial(session->trainee, session->id, record, run.trajectory));
    if (on_trial && !on_trial(session->trials.back())) return {};
  }
  store.FinishSession(session->trainee, session->id);
  session->complete = true;
  return {};
}

}  // namespace hst::dev
