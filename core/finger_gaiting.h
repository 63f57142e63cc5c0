// The classical baseline (thesis ch. 5.3, Table 5.2): finger gaiting. The hand keeps a stable
// force-closure grasp, rolls the disk by at most ~25 deg, releases, moves back and regrasps,
// round after round until the vision-measured angle reaches phi_d. Each round's roll is what is
// left to go (capped), so the last round corrects the slip of the earlier ones.
#pragma once

#include <array>
#include <optional>

#include "core/hand_geometry.h"
#include "core/quintic_segment.h"
#include "core/spin_controller.h"
#include "core/spin_params.h"

namespace hst::core {

class FingerGaitingTask : public HandTask {
 public:
  FingerGaitingTask(const HandGeometry& hand, const SpinParams& params, double target_rad);

  HandReference Step(const HandSensors& sensors, const VisionFrame* frame) override;
  HandPhase phase() const override;
  bool finished() const override { return stage_ == Stage::kDone; }
  double manipulation_start_s() const override { return first_squeeze_end_s_; }

  int rounds() const { return rounds_; }
  // the pose the hand starts (and every round regrasps) from: tips clear of the rim, turned
  // half a full roll counter-clockwise
  static HandJoints StartPose(const HandGeometry& hand, const SpinParams& params);

 private:
  enum class Stage { kWaitFrame, kGrasp, kSqueeze, kRoll, kRelease, kReturn, kDone };

  void Enter(Stage stage, double t_s);
  HandJoints PoseAt(double rho_m, const std::array<double, 2>& theta) const;

  HandGeometry hand_;
  SpinParams params_;
  double target_rad_;
  Stage stage_ = Stage::kWaitFrame;
  double stage_start_s_ = 0.0;
  double wait_after_s_ = 0.0;           // a usable frame must be captured after this
  std::optional<double> measured_rad_;  // latest usable vision angle
  double roll_rad_ = 0.0;               // this round's roll
  double roll_time_s_ = 0.0;
  std::array<double, 2> theta_start_{};  // tip polar angles at each grasp
  std::array<double, 2> theta_end_{};    // ... at the end of the roll
  std::array<QuinticSegment, 4> back_;   // the return move
  HandReference last_;                   // reference of the previous step (held by some stages)
  double last_t_s_ = 0.0;
  double first_touch_s_[2];
  int rounds_ = 0;
  double first_squeeze_end_s_ = 0.0;
};

}  // namespace hst::core
