#include "devices/falcon_homing.h"

#include "devices/falcon_packet.h"

namespace hst::dev {

const char* FalconHomingStateName(FalconHomingState state) {
  switch (state) {
    case FalconHomingState::kUnhomed: return "unhomed";
    case FalconHomingState::kHoming: return "homing";
    case FalconHomingState::kSettling: return "settling";
    case FalconHomingState::kHomed: return "homed";
  }
  return "unknown";
}

void FalconHoming::Start(double t_s) {
  state_ = FalconHomingState::kHoming;
  homing_since_s_ = t_s;
}

void FalconHoming::Reset() { state_ = FalconHomingState::kUnhomed; }

bool FalconHoming::Update(std::uint8_t homing_status, double t_s) {
  const bool all = (homing_status & kFalconAllHomed) == kFalconAllHomed;
  switch (state_) {
    case FalconHomingState::kUnhomed:
      return false;
    case FalconHomingState::kHoming:
      if (!all) return false;
      state_ = FalconHomingState::kSettling;
      homed_at_s_ = t_s;
      return true;
    case FalconHomingState::kSettling:
    case FalconHomingState::kHomed:
      if (!all) {
        // lost a bit (firmware reset, glitch): positions are untrustworthy again
        state_ = FalconHomingState::kHoming;
        homing_since_s_ = t_s;
        return false;
      }
      if (state_ == FalconHomingState::kSettling && t_s - homed_at_s_ >= settle_s_) {
        state_ = FalconHomingState::kHomed;
      }
      return false;
  }
  return false;
}

std::uint8_t FalconHoming::Leds() const {
  switch (state_) {
    case FalconHomingState::kUnhomed: return 0;
    case FalconHomingState::kHoming: return kFalconLedRed;
    case FalconHomingState::kSettling:
    case FalconHomingState::kHomed: return kFalconLedGreen;
  }
  return 0;
}

const char* FalconHoming::Prompt() const {
  switch (state_) {
    case FalconHomingState::kUnhomed: return "not homed";
    case FalconHomingState::kHoming:
      return "homing: pull the grip all the way out toward you, then push it straight back in";
    case FalconHomingState::kSettling: return "homed; letting the position settle before enabling forces";
    case FalconHomingState::kHomed: return "homed";
  }
  return "";
}

double FalconHoming::HomingElapsed(double t_s) const {
  return state_ == FalconHomingState::kHoming ? t_s - homing_since_s_ : 0.0;
}

}  // namespace hst::dev
