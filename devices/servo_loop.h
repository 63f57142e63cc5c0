// The 1 kHz servo loop: the one place where forces are computed and sent to a haptic device.
//
// Each tick:  commands in -> device.BeginTick/Read -> force effects (guidance controller, streamed
// set-point, workspace walls, damping, application effects) -> SafetyFilter -> device.WriteForce
// -> recorder tap -> snapshot out.
//
// Two ways to run the same Tick code:
//   - virtual time: Step(dt_s) advances the loop's clock by dt_s and runs one tick on the calling
//     thread (tests, the CLI's record/guide commands: deterministic and faster than real time);
//   - real time: Start() runs ticks on a dedicated thread at absolute 1 ms deadlines
//     (clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC), SCHED_FIFO when the system allows it
//     (otherwise one warning and normal scheduling), optionally with mlockall. A tick later than
//     the next deadline counts as an overrun and the schedule restarts from now (no catch-up
//     burst); later than max_lateness_s is a missed-deadline fault.
// Nothing in a tick allocates, locks or logs. Exceptions from effects are caught (fault).
//
// Threading: Send/Latest/DrainSnapshots/Stop from ONE application thread (the UI); the rings are
// single-producer single-consumer. In virtual time everything runs on that one thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "core/guidance.h"
#include "devices/force_effects.h"
#include "devices/haptic_device.h"
#include "devices/latest_value.h"
#include "devices/loop_statistics.h"
#include "devices/safety_filter.h"
#include "devices/servo_types.h"
#include "devices/spsc_ring.h"

namespace hst::dev {

class Recorder;

// clang-format off
struct ServoConfig {
  double period_s = 0.001;               // nominal tick period (1 kHz)
  SafetyLimits safety;                   // user cap, ramp, lateness, watchdogs (device limit from Spec())
  bool enabled_at_start = true;          // forces on from the first tick (ramped)
  bool walls = true;                     // workspace walls from the start
  WorkspaceWallOptions wall_options;
  double damping_Ns_per_m = 0.0;         // viscous damping field (0 = off)
  int realtime_priority = 80;            // SCHED_FIFO priority of the servo thread; 0 = don't ask
  bool lock_memory = false;              // mlockall(MCL_CURRENT | MCL_FUTURE) at Start
  int cpu = -1;                          // pin the servo thread to this CPU; -1 = anywhere
  double spin_before_deadline_s = 0.0;   // sleep until this long before each deadline, then
                                         // busy-wait: less wake-up jitter for that much CPU
  std::size_t command_capacity = 256;    // commands in flight
  std::size_t snapshot_capacity = 2048;  // history ring for DrainSnapshots (2 s at 1 kHz); 0 = none
};
// clang-format on

class ServoLoop {
 public:
  // the device must be open and outlive the loop; its Spec() sets the force limit and walls
  explicit ServoLoop(HapticDevice& device, const ServoConfig& config = {});
  ~ServoLoop();  // stops the thread, writes zero force, frees the trajectories
  ServoLoop(const ServoLoop&) = delete;
  ServoLoop& operator=(const ServoLoop&) = delete;

  // before the first tick only: extra effects (not owned) and a recorder tap (not owned)
  void AddEffect(ForceEffect* effect);
  void AttachRecorder(Recorder* recorder);

  // -- virtual time -------------------------------------------------------------------------------
  // advance the loop's clock by dt_s and run one tick on this thread (not while running())
  void Step(double dt_s);
  // Step(period) n times
  void StepFor(double seconds);

  // -- real time ----------------------------------------------------------------------------------
  // start the servo thread; false with *error set when the thread cannot start. When SCHED_FIFO
  // or mlockall is refused the loop still runs and *warning (also printed once to stderr) says so
  bool Start(std::string* error, std::string* warning = nullptr);
  // stop the thread (zero force is written on the way out); safe to call twice. In virtual time
  // it writes zero force after the last Step, so ending a loop never leaves a force on the device
  void Stop();
  bool running() const { return running_.load(std::memory_order_acquire); }
  bool realtime_scheduling() const { return realtime_.load(std::memory_order_acquire); }
  // seconds of real time since the servo thread last finished a tick (a UI stall banner)
  double SecondsSinceLastTick() const;
  // CLOCK_MONOTONIC (ns) of loop time zero in real time; 0 before Start (and in virtual time)
  std::int64_t start_time_ns() const { return start_time_ns_.load(std::memory_order_acquire); }

  // -- the application side -----------------------------------------------------------------------
  // queue a command for the next tick; false when the queue is full (nothing sent)
  bool Send(const ServoCommand& command);
  // hand a trajectory to the loop (kSetTrajectory); false when the queue is full
  bool SetTrajectory(core::ReferenceTrajectory trajectory);
  // the most recent snapshot (default-constructed before the first tick); true when it is newer
  // than the one the previous call returned
  bool Latest(ServoSnapshot* snapshot);
  // every snapshot since the last call, oldest first (appended to *out); returns how many. The
  // history ring holds snapshot_capacity ticks: a caller that drains less often loses the newest
  // ticks (counted in LoopStats::snapshot_drops), never blocks the loop
  std::size_t DrainSnapshots(std::vector<ServoSnapshot>* out);

  const ServoConfig& config() const { return config_; }
  const DeviceSpec& spec() const { return spec_; }
  double time_s() const { return t_s_; }  // loop time of the last tick (virtual time: same thread only)

 private:
  // one tick at loop time t_s; in real time deadline_ns is its CLOCK_MONOTONIC deadline, so a
  // stall inside the tick (a blocking read, a slow effect) is caught before the force is written
  void Tick(double t_s, double lateness_s, bool overrun, std::int64_t deadline_ns = 0);
  void ApplyCommand(const ServoCommand& command, double t_s);
  void Cue(OperatorCue cue);
  void Retire(const core::ReferenceTrajectory* trajectory);
  void CollectRetired();
  void ThreadMain();

  // clang-format off
  HapticDevice& device_;
  ServoConfig config_;
  DeviceSpec spec_;
  SafetyFilter safety_;
  LoopStatistics statistics_;
  WorkspaceWalls walls_;
  core::GuidanceController guidance_;
  const core::ReferenceTrajectory* trajectory_ = nullptr;   // owned, guidance path
  std::vector<ForceEffect*> effects_;                        // application effects, not owned
  Recorder* recorder_ = nullptr;                             // not owned

  SpscRing<ServoCommand> commands_;                          // UI -> loop
  SpscRing<ServoSnapshot> snapshots_;                        // loop -> UI: every tick (plots, logs)
  LatestValue<ServoSnapshot> latest_;                        // loop -> UI: the newest tick
  ServoSnapshot taken_;                                      // UI side: the newest tick taken so far
  SpscRing<const core::ReferenceTrajectory*> retired_;       // loop -> UI: trajectories to free

  // servo-thread state
  DeviceState state_;
  bool enabled_ = true;
  bool walls_on_ = true;
  double damping_Ns_per_m_ = 0.0;
  bool setpoint_active_ = false;
  SetpointSpring setpoint_;
  double setpoint_stamp_s_ = 0.0;        // loop time of the last set-point refresh
  bool gains_clamped_ = false;
  core::GuidancePhase last_phase_ = core::GuidancePhase::kIdle;
  double t_s_ = 0.0;                     // loop time of the last tick
  bool ticked_ = false;
  bool stepped_since_stop_ = false;        // virtual time: Stop owes the device a zero force
  std::uint64_t tick_ = 0;

  // real-time thread
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> realtime_{false};
  std::atomic<std::int64_t> last_tick_end_ns_{0};  // CLOCK_MONOTONIC of the last tick's end
  std::atomic<std::int64_t> start_time_ns_{0};     // CLOCK_MONOTONIC of loop time zero
  // clang-format on
};

}  // namespace hst::dev
