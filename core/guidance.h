// Haptic guidance along a reproduced trajectory (the paper's "skill playback", Sec. II-III.E):
// a PID pulls the grip toward a moving set-point.
//
//   approach  the set-point travels from wherever the grip is to the path's start on a
//             minimum-jerk profile at a gentle mean speed
//   settle    it holds the start point for a moment, so the trainee feels where the path begins
//   follow    it follows the reference (the GMR mean) at the recorded speed, time-scalable
//   release   it holds the end point while the force fades to zero
//   done      no force
//
// Options beyond the paper (haptics.md Sec. 3): a force multiplier per trial (fading schedules),
// and assist-as-needed, where the force grows with the trainee's Mahalanobis distance from the GMR
// tube, so a trainee inside the tube feels little force.
//
// Allocation-free after SetTrajectory; one Update per servo tick. Units SI, device frame.
#pragma once

#include <Eigen/Core>

#include "core/pid.h"
#include "core/reference_trajectory.h"

namespace hst::core {

enum class GuidancePhase { kIdle, kApproach, kSettle, kFollow, kRelease, kDone };
const char* GuidancePhaseName(GuidancePhase phase);  // "idle", "approach", ...

// clang-format off
struct AssistAsNeeded {
  bool enabled = false;
  double inside_sigma = 1.0;      // Mahalanobis distance up to which only min_gain acts
  double outside_sigma = 3.0;     // distance from which the full gain acts (smoothstep between)
  double min_gain = 0.05;         // force multiplier inside the tube
  double tube_floor_m = 0.002;    // standard deviation added in every direction: a GMR tube can be
                                  // thinner than a hand can hold, and a path without a tube gets
                                  // an isotropic one of this radius
};

struct GuidanceOptions {
  PidGains gains = DefaultGuidancePidGains();
  double time_scale = 1.0;               // duration multiplier for the follow phase: 2 = half speed
  double gain = 1.0;                     // force multiplier of this trial (fading schedules), >= 0
  AssistAsNeeded assist;
  double approach_speed_m_per_s = 0.04;  // mean speed of the approach set-point
  double approach_min_s = 0.8;           // shortest approach
  double settle_s = 0.5;                 // hold at the start before following
  double release_s = 0.5;                // force fade-out at the end
};

struct GuidanceStatus {
  GuidancePhase phase = GuidancePhase::kIdle;
  double progress = 0.0;                 // fraction of the follow phase done, 0..1
  double reference_t_s = 0.0;            // time on the reference's own clock being followed
  Eigen::Vector3d p_ref_m = Eigen::Vector3d::Zero();  // the set-point this tick, m
  double error_m = 0.0;                  // |set-point - grip|, m
  double tube_distance = 0.0;            // Mahalanobis distance from the tube (follow, assist on)
  double gain = 0.0;                     // total force multiplier this tick (trial gain x assist x fade)
  double follow_rms_error_m = 0.0;       // RMS of error_m over the follow phase so far
  long follow_ticks = 0;                 // ticks in the follow phase so far
};
// clang-format on

// a per-trial force multiplier falling linearly from first_gain (trial 0) to last_gain
// (trial trials-1) and staying there (Heuer & Luettgen 2014's fading guidance)
// clang-format off
struct FadingSchedule {
  double first_gain = 1.0;
  double last_gain = 0.2;
  int trials = 5;
  double GainForTrial(int trial) const;
};
// clang-format on

class GuidanceController {
 public:
  GuidanceController() = default;

  // the path to follow; not owned, must outlive its use; stops any guidance in progress (idle)
  void SetTrajectory(const ReferenceTrajectory* trajectory);
  const ReferenceTrajectory* trajectory() const { return trajectory_; }

  // begin a guided run; the approach starts from the grip position of the next Update;
  // false (and nothing changes) without a trajectory
  bool Start(const GuidanceOptions& options);
  // end early: hold the current set-point and fade out over release_s
  void Stop();
  // drop everything at once: idle, no force (after a fault)
  void Abort();

  // the guidance force on the grip at time t_s, dt_s after the previous tick, grip at p_m
  Eigen::Vector3d Update(double t_s, double dt_s, const Eigen::Vector3d& p_m);

  const GuidanceStatus& status() const { return status_; }
  const GuidanceOptions& options() const { return options_; }
  // approach, settle, follow or release: the controller is producing force
  bool active() const;

 private:
  void Enter(GuidancePhase phase, double t_s);
  // the assist-as-needed multiplier at the grip position; *distance = Mahalanobis distance
  double AssistGain(const ReferencePoint& ref, const Eigen::Vector3d& p_m, double* distance) const;

  // clang-format off
  const ReferenceTrajectory* trajectory_ = nullptr;
  GuidanceOptions options_;
  GuidanceStatus status_;
  Pid pid_;
  bool started_ = false;                 // Start() called, first Update not yet seen
  double phase_start_s_ = 0.0;           // when the current phase began
  Eigen::Vector3d approach_from_m_ = Eigen::Vector3d::Zero();  // grip position when the approach began
  double approach_s_ = 0.0;              // approach duration
  double release_from_gain_ = 0.0;       // force multiplier when the release began
  Eigen::Vector3d hold_m_ = Eigen::Vector3d::Zero();  // set-point held during release
  double squared_error_sum_ = 0.0;       // over the follow phase, m^2
  // clang-format on
};

}  // namespace hst::core
