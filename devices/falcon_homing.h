// Homing of the Falcon: the encoders are relative until the user pulls the grip all the way
// out and pushes it back in; then the firmware sets one "homed" bit per encoder and the
// coordinate system jumps. Position-based forces before (and right after) that jump would
// throw the grip around, so forces are allowed only once all three bits have been set for a
// settle time.
//
//   kUnhomed --Start--> kHoming (red LED, homing bit on, user prompted)
//   kHoming  --all 3 bits--> kSettling (green LED, still no forces)
//   kSettling --settle_s elapsed--> kHomed (green LED, forces allowed)
//   kSettling/kHomed --a bit drops--> kHoming (forces off again)
#pragma once

#include <cstdint>

namespace hst::dev {

enum class FalconHomingState : std::uint8_t { kUnhomed, kHoming, kSettling, kHomed };

const char* FalconHomingStateName(FalconHomingState state);

class FalconHoming {
 public:
  explicit FalconHoming(double settle_s = 0.5) : settle_s_(settle_s) {}

  // begin homing at time t_s (homing bit on from now on)
  void Start(double t_s);
  void Reset();
  // feed the homing status bits of each fresh report; returns true on the tick the
  // coordinate system became valid (kHoming -> kSettling), so callers can reset estimates
  bool Update(std::uint8_t homing_status, double t_s);

  FalconHomingState state() const { return state_; }
  bool ForcesAllowed() const { return state_ == FalconHomingState::kHomed; }
  // the homing-mode bit to send (libnifalcon and HAPI keep it set in every packet)
  bool HomingBit() const { return state_ != FalconHomingState::kUnhomed; }
  // kFalconLed* bits that show the state: red until homed, green after
  std::uint8_t Leds() const;
  // what to tell the user now; a static string
  const char* Prompt() const;
  // seconds spent in kHoming so far (for "homing gesture not completed" timeouts)
  double HomingElapsed(double t_s) const;

 private:
  double settle_s_;
  FalconHomingState state_ = FalconHomingState::kUnhomed;
  double homing_since_s_ = 0.0;
  double homed_at_s_ = 0.0;
};

}  // namespace hst::dev
