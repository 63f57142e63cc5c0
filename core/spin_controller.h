// The hand's 1 kHz controller (thesis eq. 4.1) and the phase machine of the spinning task.
//
//   tau = J(theta)^T F_d + K_P (theta_d - theta) + K_D (theta_dot_d - theta_dot)
//
// It reads only the hand's own sensors (encoders, tachometers, fingertip touch and force) and
// the delayed vision frames; the disk's true state is never used. References come from a
// HandTask: the spinning task (scripted expert or learned profile, then the vision-triggered
// catch) or the finger-gaiting baseline.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "core/catch_primitive.h"
#include "core/catch_trigger.h"
#include "core/hand_geometry.h"
#include "core/hand_sensors.h"
#include "core/spin_params.h"
#include "core/spin_reference.h"
#include "core/vision_channel.h"

namespace hst::core {

// clang-format off
// the phases of the spinning task and of finger gaiting
enum class HandPhase {
  kOpen,          // open pose, not touching
  kGrasp,         // closing, then squeezing
  kWindUp,        // pre-motion: rolling the disk counter-clockwise
  kSpin,          // impulsive spin
  kRelease,       // opening while keeping rim speed
  kFreeRotation,  // disk coasting, fingers returning to the catch-ready pose
  kCatch,         // closing on the moving disk
  kHold,          // holding the stopped disk
  kRoll,          // finger gaiting: rolling the held disk
  kRegrasp,       // finger gaiting: moving back to the next grasp
};
// clang-format on

const char* HandPhaseName(HandPhase phase);

// eq. 4.1 with the forces given in each tip's contact frame (normal into the disk, tangential
// clockwise) at the *measured* tip position, then clamped to the motor limits
HandJoints ControlTorques(const HandGeometry& hand, const ControlGains& gains,
                          const HandSensors& sensors, const HandReference& ref);

// where the references come from, step by step
class HandTask {
 public:
  virtual ~HandTask() = default;
  // the references for this control step; `frame` is the vision result delivered at this step
  // (nullptr when none arrived)
  virtual HandReference Step(const HandSensors& sensors, const VisionFrame* frame) = 0;
  virtual HandPhase phase() const = 0;
  // the task has reached its final state (holding a caught disk, or a gaiting target)
  virtual bool finished() const = 0;
  // when the manipulation proper starts (the first grasp is complete); completion times count
  // from here, for the spin and for finger gaiting alike
  virtual double manipulation_start_s() const = 0;
};

// catching on top of a spinning motion
// clang-format off
struct CatchPlan {
  double target_rad = 0.0;      // phi_d, clockwise
  double catch_delay_s = 0.12;  // T_a
};
// clang-format on

// The spinning task: follows a reference profile (grasp, wind-up, spin, release, return), then,
// when a catch is planned, arms the eq. 5.1 trigger once the tips are clear of the disk and runs
// the catch primitive when it fires.
class SpinTask : public HandTask {
 public:
  // gate_squeeze_on_touch: the scripted expert only pushes after feeling contact; a learned
  // profile is played open-loop as in the thesis
  SpinTask(const HandGeometry& hand, const SpinParams& params, ReferenceProfile motion,
           bool gate_squeeze_on_touch, std::optional<CatchPlan> catch_plan);

  HandReference Step(const HandSensors& sensors, const VisionFrame* frame) override;
  HandPhase phase() const override { return phase_; }
  bool finished() const override { return catch_ && catch_->holding(); }
  double manipulation_start_s() const override { return motion_.timeline.squeeze_end_s; }

  const ReferenceProfile& motion() const { return motion_; }
  const CatchTrigger* trigger() const { return trigger_ ? &*trigger_ : nullptr; }
  // when the catch fired; NaN when it has not
  double fire_time_s() const { return fire_time_s_; }
  // from when the catch may fire: the tips have let go of the disk (return start) and cleared it
  double arm_time_s() const { return motion_.timeline.return_start_s + params_.catching.arm_after_release_s; }

 private:
  HandPhase MotionPhase(double t_s) const;

  HandGeometry hand_;
  SpinParams params_;
  ReferenceProfile motion_;
  bool gate_squeeze_;
  std::optional<CatchPlan> catch_plan_;
  std::optional<CatchTrigger> trigger_;
  std::optional<CatchPrimitive> catch_;
  double first_touch_s_[2];
  double fire_time_s_;
  HandPhase phase_ = HandPhase::kOpen;
};

}  // namespace hst::core
