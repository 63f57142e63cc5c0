// Commands to the simulated person holding a simulated grip (devices/hand.h). They travel with
// the servo loop's commands (devices/servo_types.h) so that they reach the hand on the servo
// thread; real devices ignore them.
#pragma once

#include <Eigen/Core>

namespace hst::dev {

// clang-format off
enum class OperatorCommandType {
  kSetTarget,     // mouse hand: move the hand toward p_D_m
  kPerform,       // scripted expert: perform demonstration `index`; novice: an unguided attempt
  kSetCondition,  // novice: eyes_open for the trials that follow
  kCue,           // sent by the servo loop itself: `cue` says what the guidance is doing
};

// what the guidance is doing, as a trainee would hear or feel it (a start beep, the pull stopping)
enum class OperatorCue {
  kNone,
  kGuidanceStarted,   // the device begins moving the hand to the start
  kFollowStarted,     // the guided movement along the skill begins
  kFollowEnded,       // the guided movement reached its end
  kGuidanceStopped,   // guidance released, or aborted by a fault
};

struct OperatorCommand {
  OperatorCommandType type = OperatorCommandType::kSetTarget;
  Eigen::Vector3d p_D_m = Eigen::Vector3d::Zero();  // kSetTarget: hand target, device frame, m
  int index = 0;                                    // kPerform: which demonstration
  bool eyes_open = true;                            // kSetCondition
  OperatorCue cue = OperatorCue::kNone;             // kCue
};
// clang-format on

}  // namespace hst::dev
