// The scripted expert: performs recorded or generated gestures (core/gesture.h) the way an
// instructor demonstrates on a Falcon, so the teacher workflow runs without a person.
//
// For demonstration i (OperatorCommandType::kPerform, index i): move the grip to the gesture's
// start (minimum jerk), pause, press the record button (the Falcon's centre button) a moment
// before moving, follow the gesture's path (its own minimum-jerk strokes, variability and tremor
// come from the generator), keep the button down a moment after the last stroke, release it and
// rest. The hand holds the grip firmly (600 N/m), so the recorded grip path lags the intended one
// only by the grip's own dynamics. Performances are generated before the run: nothing allocates
// on the servo thread.
#pragma once

#include <cstdint>
#include <vector>

#include "core/reference_trajectory.h"
#include "devices/hand.h"

namespace hst::dev {

// clang-format off
struct ExpertHandOptions {
  double stiffness_N_per_m = 600.0;      // a firm grip
  double damping_Ns_per_m = 8.0;
  double approach_speed_m_per_s = 0.08;  // mean speed moving to the start
  double approach_min_s = 0.6;
  double pause_s = 0.4;                  // still at the start before pressing the button
  double press_lead_s = 0.15;            // button down this long before the movement starts
  double release_lag_s = 0.15;           // and up this long after it ends
  std::uint32_t record_button = 0x4;     // the button the expert presses while demonstrating
};
// clang-format on

class ExpertHand : public Hand {
 public:
  // performances[i] is demonstration i: its path over its own time (starting at 0)
  explicit ExpertHand(std::vector<core::ReferenceTrajectory> performances, const ExpertHandOptions& options = {});

  const char* kind() const override { return "expert"; }
  void Reset(const Eigen::Vector3d& p_D_m) override;
  HandCoupling Update(const GripSense& grip, double dt_s) override;
  // kPerform: demonstration `index` (modulo the number prepared); ignored while busy
  void Apply(const OperatorCommand& command) override;
  bool busy() const override { return phase_ != Phase::kIdle; }

  int performances() const { return static_cast<int>(performances_.size()); }
  int completed() const { return completed_; }  // demonstrations finished so far

 private:
  enum class Phase { kIdle, kApproach, kPause, kPerform, kRelease };

  std::vector<core::ReferenceTrajectory> performances_;
  ExpertHandOptions options_;
  Phase phase_ = Phase::kIdle;
  const core::ReferenceTrajectory* current_ = nullptr;
  double t_s_ = 0.0;               // hand clock (sum of dt)
  double phase_start_s_ = 0.0;
  double approach_s_ = 0.0;
  Eigen::Vector3d x_D_m_ = Eigen::Vector3d::Zero();     // where the hand holds the grip
  Eigen::Vector3d from_D_m_ = Eigen::Vector3d::Zero();  // approach start
  int completed_ = 0;
};

}  // namespace hst::dev
