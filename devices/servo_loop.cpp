#include "devices/servo_loop.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

#include "core/error.h"
#include "devices/recorder.h"

namespace hst::dev {

namespace {

constexpr int kMaxCommandsPerTick = 32;  // bounds the tick's work even if the UI floods the queue

std::int64_t MonotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

timespec ToTimespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  return ts;
}

// how far a guidance set-point may lie outside the device's workspace box (spline overshoot
// between samples at the edge); beyond it the path would press the hand into the end stops
constexpr double kWorkspaceTolerance_m = 0.001;

bool InsideWorkspace(const DeviceSpec& spec, const Eigen::Vector3d& p_D_m) {
  return (p_D_m.array() >= spec.workspace_min_D_m.array() - kWorkspaceTolerance_m).all() &&
         (p_D_m.array() <= spec.workspace_max_D_m.array() + kWorkspaceTolerance_m).all();
}

bool TrajectoryInsideWorkspace(const DeviceSpec& spec, const core::ReferenceTrajectory& trajectory) {
  const Eigen::MatrixXd& p = trajectory.positions_m();
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    if (!InsideWorkspace(spec, p.row(i).transpose())) return false;
  return true;
}

SafetyLimits LimitsFor(const ServoConfig& config, const DeviceSpec& spec) {
  SafetyLimits limits = config.safety;
  limits.device_max_force_N = spec.max_force_N;
  return limits;
}

}  // namespace

ServoLoop::ServoLoop(HapticDevice& device, const ServoConfig& config)
    : device_(device),
      config_(config),
      spec_(device.Spec()),
      safety_(LimitsFor(config, spec_)),
      statistics_(config.period_s),
      walls_(spec_, config.wall_options),
      commands_(config.command_capacity),
      snapshots_(std::max<std::size_t>(config.snapshot_capacity, 2)),
      retired_(64) {
  HST_ASSERT(config.period_s > 0 && "the servo period must be positive");
  enabled_ = config.enabled_at_start;
  walls_on_ = config.walls;
  damping_Ns_per_m_ = std::clamp(config.damping_Ns_per_m, 0.0, spec_.max_damping_Ns_per_m);
  if (enabled_) safety_.Arm(0.0);
  effects_.reserve(8);
}

ServoLoop::~ServoLoop() {
  Stop();
  // trajectories still in flight or retired, and the current one
  ServoCommand command;
  while (commands_.Pop(&command)) delete command.trajectory;
  CollectRetired();
  delete trajectory_;
}

void ServoLoop::AddEffect(ForceEffect* effect) {
  HST_ASSERT(!ticked_ && !running() && "add effects before the loop's first tick");
  HST_ASSERT(effect != nullptr && "AddEffect needs an effect");
  effects_.push_back(effect);
}

void ServoLoop::AttachRecorder(Recorder* recorder) {
  HST_ASSERT(!ticked_ && !running() && "attach the recorder before the loop's first tick");
  recorder_ = recorder;
}

// ---------------------------------------------------------------------------------------------
// virtual time

void ServoLoop::Step(double dt_s) {
  HST_ASSERT(!running() && "Step is for virtual time; the loop is running in real time");
  HST_ASSERT(dt_s > 0 && "Step needs a positive dt");
  stepped_since_stop_ = true;
  const double t_s = ticked_ ? t_s_ + dt_s : dt_s;
  // lateness against a deadline one period after the previous tick
  const double lateness_s = std::max(0.0, dt_s - config_.period_s);
  Tick(t_s, lateness_s, lateness_s > config_.period_s);
}

void ServoLoop::StepFor(double seconds) {
  const auto n = static_cast<long>(std::llround(seconds / config_.period_s));
  for (long i = 0; i < n; ++i) Step(config_.period_s);
}

// ---------------------------------------------------------------------------------------------
// real time

bool ServoLoop::Start(std::string* error, std::string* warning) {
  if (running()) return true;
  HST_ASSERT(!ticked_ && "a loop runs either in virtual time or in real time, not both");
  std::string warnings;
  if (config_.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    warnings += std::string("memory could not be locked (mlockall: ") + std::strerror(errno) +
                "); page faults may delay the servo loop. ";
  }
  stop_requested_.store(false, std::memory_order_release);
  running_.store(true, std::memory_order_release);
  try {
    thread_ = std::thread(&ServoLoop::ThreadMain, this);
  } catch (const std::exception& e) {
    running_.store(false, std::memory_order_release);
    if (error != nullptr) *error = std::string("could not start the servo thread: ") + e.what();
    return false;
  }
  if (config_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(config_.cpu, &set);
    if (pthread_setaffinity_np(thread_.native_handle(), sizeof(set), &set) != 0) {
      warnings += "the servo thread could not be pinned to CPU " + std::to_string(config_.cpu) + ". ";
    }
  }
  if (config_.realtime_priority > 0) {
    sched_param param{};
    param.sched_priority = config_.realtime_priority;
    const int rc = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &param);
    if (rc == 0) {
      realtime_.store(true, std::memory_order_release);
    } else {
      warnings += std::string("real-time scheduling refused (SCHED_FIFO priority ") +
                  std::to_string(config_.realtime_priority) + ": " + std::strerror(rc) +
                  "); the servo loop runs with normal priority and may jitter under load. Grant "
                  "rtprio (limits.conf) or CAP_SYS_NICE to fix it.";
    }
  }
  if (!warnings.empty()) {
    // one warning per process: the loop may be started many times (tests, sessions)
    static std::atomic<bool> warned{false};
    if (!warned.exchange(true)) std::fprintf(stderr, "warning: %s\n", warnings.c_str());
    if (warning != nullptr) *warning = warnings;
  }
  return true;
}

void ServoLoop::Stop() {
  if (!thread_.joinable()) {
    // virtual time: the last tick's force would otherwise stay on the motors after the loop ends
    // (once: a loop stopped earlier must not zero a device another loop drives now)
    if (stepped_since_stop_) device_.WriteForce(Eigen::Vector3d::Zero());
    stepped_since_stop_ = false;
    return;
  }
  stop_requested_.store(true, std::memory_order_release);
  thread_.join();
  running_.store(false, std::memory_order_release);
  realtime_.store(false, std::memory_order_release);
}

double ServoLoop::SecondsSinceLastTick() const {
  const std::int64_t last = last_tick_end_ns_.load(std::memory_order_acquire);
  return last == 0 ? 0.0 : static_cast<double>(MonotonicNs() - last) * 1e-9;
}

void ServoLoop::ThreadMain() {
  const auto period_ns = static_cast<std::int64_t>(std::llround(config_.period_s * 1e9));
  const double spin_s = std::clamp(config_.spin_before_deadline_s, 0.0, config_.period_s);
  const auto spin_ns = static_cast<std::int64_t>(std::llround(spin_s * 1e9));
  const std::int64_t t0_ns = MonotonicNs();
  start_time_ns_.store(t0_ns, std::memory_order_release);
  std::int64_t deadline_ns = t0_ns;
  while (!stop_requested_.load(std::memory_order_acquire)) {
    deadline_ns += period_ns;
    const timespec wake = ToTimespec(deadline_ns - spin_ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
    }
    std::int64_t now_ns = MonotonicNs();
    while (spin_ns > 0 && now_ns < deadline_ns) now_ns = MonotonicNs();
    const std::int64_t lateness_ns = now_ns - deadline_ns;
    const bool overrun = lateness_ns > period_ns;
    Tick(static_cast<double>(now_ns - t0_ns) * 1e-9, static_cast<double>(lateness_ns) * 1e-9, overrun, deadline_ns);
    last_tick_end_ns_.store(MonotonicNs(), std::memory_order_release);
    // after an overrun, restart the schedule from now instead of bursting to catch up
    if (overrun) deadline_ns = now_ns;
  }
  device_.WriteForce(Eigen::Vector3d::Zero());
}

// ---------------------------------------------------------------------------------------------
// the application side

bool ServoLoop::Send(const ServoCommand& command) {
  CollectRetired();
  return commands_.Push(command);
}

bool ServoLoop::SetTrajectory(core::ReferenceTrajectory trajectory) {
  HST_ASSERT(!trajectory.empty() && "SetTrajectory needs a non-empty trajectory");
  ServoCommand command = ServoCommand::Of(ServoCommandType::kSetTrajectory);
  command.trajectory = new core::ReferenceTrajectory(std::move(trajectory));
  if (Send(command)) return true;
  delete command.trajectory;
  return false;
}

bool ServoLoop::Latest(ServoSnapshot* snapshot) {
  CollectRetired();
  const bool fresh = latest_.Take(&taken_);
  *snapshot = taken_;
  return fresh;
}

std::size_t ServoLoop::DrainSnapshots(std::vector<ServoSnapshot>* out) {
  CollectRetired();
  std::size_t n = 0;
  ServoSnapshot snapshot;
  while (snapshots_.Pop(&snapshot)) {
    out->push_back(snapshot);
    ++n;
  }
  return n;
}

void ServoLoop::CollectRetired() {
  const core::ReferenceTrajectory* trajectory = nullptr;
  while (retired_.Pop(&trajectory)) delete trajectory;
}

void ServoLoop::Retire(const core::ReferenceTrajectory* trajectory) {
  if (trajectory == nullptr) return;
  // freed on the application thread; only if the UI never collects does the servo thread free it
  if (!retired_.Push(trajectory)) delete trajectory;
}

// ---------------------------------------------------------------------------------------------
// the tick

void ServoLoop::Cue(OperatorCue cue) {
  OperatorCommand command;
  command.type = OperatorCommandType::kCue;
  command.cue = cue;
  device_.ApplyOperatorCommand(command);
}

void ServoLoop::ApplyCommand(const ServoCommand& command, double t_s) {
  switch (command.type) {
    case ServoCommandType::kEnable:
      if (!enabled_ || !safety_.status().armed) {
        enabled_ = true;
        if (!safety_.faulted()) safety_.Arm(t_s);
      }
      break;
    case ServoCommandType::kDisable:
      enabled_ = false;
      safety_.Disarm();
      if (guidance_.active()) Cue(OperatorCue::kGuidanceStopped);
      guidance_.Abort();
      setpoint_active_ = false;
      break;
    case ServoCommandType::kClearFault:
      safety_.ClearFault();
      if (enabled_) safety_.Arm(t_s);
      break;
    case ServoCommandType::kEmergencyStop:
      safety_.Trip(ServoFault::kEmergencyStop, "emergency force-off");
      break;
    case ServoCommandType::kSetTrajectory:
      if (guidance_.active()) Cue(OperatorCue::kGuidanceStopped);
      guidance_.SetTrajectory(command.trajectory);
      Retire(trajectory_);
      trajectory_ = command.trajectory;
      break;
    case ServoCommandType::kStartGuidance: {
      core::GuidanceOptions options = command.guidance;
      gains_clamped_ = !core::WithinStabilityLimits(options.gains, spec_.max_stiffness_N_per_m,
                                                    spec_.max_damping_Ns_per_m);
      options.gains =
          core::ClampToStabilityLimits(options.gains, spec_.max_stiffness_N_per_m, spec_.max_damping_Ns_per_m);
      // a path that leaves the workspace is refused before it pulls on anyone
      if (trajectory_ != nullptr && !TrajectoryInsideWorkspace(spec_, *trajectory_)) {
        safety_.Trip(ServoFault::kReferenceOutsideWorkspace, "the guidance path leaves the device's workspace");
        break;
      }
      guidance_.Start(options);
      break;
    }
    case ServoCommandType::kStopGuidance: guidance_.Stop(); break;
    case ServoCommandType::kSetSetpoint:
      setpoint_.p_D_m = command.p_D_m;
      setpoint_.stiffness_N_per_m = std::clamp(command.value, 0.0, spec_.max_stiffness_N_per_m);
      setpoint_active_ = true;
      setpoint_stamp_s_ = t_s;
      break;
    case ServoCommandType::kClearSetpoint: setpoint_active_ = false; break;
    case ServoCommandType::kOperator: device_.ApplyOperatorCommand(command.op); break;
    case ServoCommandType::kSetUserForceCap: safety_.SetUserCap(command.value); break;
    case ServoCommandType::kSetWalls: walls_on_ = command.flag; break;
    case ServoCommandType::kSetDamping:
      damping_Ns_per_m_ = std::isfinite(command.value) ? std::clamp(command.value, 0.0, spec_.max_damping_Ns_per_m) : 0.0;
      break;
    case ServoCommandType::kResetStatistics: statistics_.Reset(); break;
  }
}

void ServoLoop::Tick(double t_s, double lateness_s, bool overrun, std::int64_t deadline_ns) {
  const double dt_s = ticked_ ? t_s - t_s_ : config_.period_s;
  t_s_ = t_s;
  ticked_ = true;
  ++tick_;
  statistics_.OnTick(t_s, overrun);

  const bool was_faulted = safety_.faulted();
  ServoCommand command;
  for (int i = 0; i < kMaxCommandsPerTick && commands_.Pop(&command); ++i) ApplyCommand(command, t_s);

  device_.BeginTick(t_s);
  const bool fresh = device_.Read(&state_);

  // the effects, only while force may flow
  Eigen::Vector3d f_request = Eigen::Vector3d::Zero();
  bool threw = false;
  if (safety_.ForcesAllowed()) {
    try {
      f_request += guidance_.Update(t_s, dt_s, state_.p_D_m);
      // the path's own set-point (not the approach from wherever the grip was) must stay inside
      if (guidance_.status().phase == core::GuidancePhase::kFollow && !InsideWorkspace(spec_, guidance_.status().p_ref_m))
        safety_.Trip(ServoFault::kReferenceOutsideWorkspace, "the guidance set-point left the device's workspace");
      if (setpoint_active_) f_request += setpoint_.Force(state_);
      if (walls_on_) f_request += walls_.Force(t_s, state_);
      if (damping_Ns_per_m_ > 0) f_request -= damping_Ns_per_m_ * state_.v_D_m_per_s;
      for (ForceEffect* effect : effects_) f_request += effect->Force(t_s, state_);
    } catch (...) {
      threw = true;
      f_request.setZero();
    }
  }

  // a stall inside this tick counts as lateness too
  if (deadline_ns > 0) lateness_s = std::max(lateness_s, static_cast<double>(MonotonicNs() - deadline_ns) * 1e-9);
  SafetyInput input;
  input.t_s = t_s;
  input.f_D_N = f_request;
  input.lateness_s = lateness_s;
  input.device = &state_;
  input.sample_fresh = fresh;
  input.effect_threw = threw;
  input.setpoint_age_s = setpoint_active_ ? t_s - setpoint_stamp_s_ : -1.0;
  const Eigen::Vector3d f_cmd = safety_.Apply(input);
  device_.WriteForce(f_cmd);

  // a new fault ends guidance and the streamed set-point (they must be restarted deliberately)
  if (!was_faulted && safety_.faulted()) {
    guidance_.Abort();
    setpoint_active_ = false;
  }
  // tell the simulated operator what the guidance is doing
  const core::GuidancePhase phase = guidance_.status().phase;
  if (phase != last_phase_) {
    using core::GuidancePhase;
    if (phase == GuidancePhase::kApproach) Cue(OperatorCue::kGuidanceStarted);
    if (phase == GuidancePhase::kFollow) Cue(OperatorCue::kFollowStarted);
    if (last_phase_ == GuidancePhase::kFollow && guidance_.status().progress >= 1.0) Cue(OperatorCue::kFollowEnded);
    if (phase == GuidancePhase::kDone || phase == GuidancePhase::kIdle) Cue(OperatorCue::kGuidanceStopped);
    last_phase_ = phase;
  }

  if (recorder_ != nullptr) {
    RecordSample sample;
    sample.t_s = t_s;
    sample.p_D_m = state_.p_D_m;
    sample.v_D_m_per_s = state_.v_D_m_per_s;
    sample.f_cmd_D_N = f_cmd;
    sample.buttons = state_.buttons;
    recorder_->OnTick(sample);
  }

  ServoSnapshot& snapshot = latest_.back();
  snapshot.tick = tick_;
  snapshot.t_s = t_s;
  snapshot.device = state_;
  snapshot.sample_fresh = fresh;
  snapshot.f_request_D_N = f_request;
  snapshot.f_cmd_D_N = f_cmd;
  snapshot.enabled = enabled_;
  snapshot.safety = safety_.status();
  snapshot.guidance = guidance_.status();
  snapshot.guidance_gains_clamped = gains_clamped_;
  snapshot.setpoint_active = setpoint_active_;
  snapshot.walls = walls_on_;
  snapshot.recording = recorder_ != nullptr && recorder_->recording_in_loop();
  snapshot.stats = statistics_.published();
  if (config_.snapshot_capacity > 0 && !snapshots_.Push(snapshot)) statistics_.OnSnapshotDropped();
  latest_.Publish();
}

}  // namespace hst::dev
