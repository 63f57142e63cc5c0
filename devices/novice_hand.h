// The scripted novice: a simulated trainee so the trainee workflow (guided practice, eyes open or
// closed, then unguided attempts, scored) can be run and tested end to end. It is a MODEL with
// stated parameters, not a claim about how people learn.
//
// The model
//   Holding. The hand holds the grip through a spring-damper (hand_stiffness, hand_damping) at a
//   point x that the novice moves.
//   Being guided (any time it is not performing on its own). The novice yields to the device: it
//   moves x toward where it feels the grip being taken, as it felt it reaction_delay_s ago,
//   extrapolated along the felt velocity to make up `anticipation` of its lag:
//       dx/dt = (target - x) / T,   T = follow_time_constant_s,  d = reaction_delay_s
//       target = (1 - w) (p(t - d) + g anticipation (d + T) v(t - d)) + w m(phase)
//   where g = min(1, |felt pull| / 0.5 N): it anticipates only while it feels being pulled, so a
//   hand left alone comes to rest, and
//   w, how much it leads with its own memory m of the path, grows with practice up to
//   lead_with_memory (0 before any practice), during the guided movement only.
//   Learning. During each guided movement (between the loop's kFollowStarted and kFollowEnded
//   cues) it senses its own path every 5 ms. At the end the path, resampled to 100 knots over the
//   movement's phase, plus a smooth perception error (RMS perception_noise_{open,closed}_m), is
//   averaged into the memory with weight max(1 / (n + 1), learning_rate_floor) after n earlier
//   trials (a running mean that keeps adapting), and the duration likewise with a relative
//   timing error (timing_noise_{open,closed}). Eyes closed means proprioception alone: larger
//   errors.
//   Trying alone (OperatorCommandType::kPerform). It moves to the remembered start, pauses,
//   presses the record button and replays its memory over its remembered duration, with a smooth
//   motor drift whose RMS sharpens with practice,
//       motor_noise(n) = floor + (motor_noise - floor) exp(-n / practice_constant)
//   (times eyes_closed_motor_factor with eyes closed), a relative timing error, and tremor
//   (sinusoid of tremor_m at tremor_Hz). Before any practice it knows nothing: it makes a small
//   hesitant wandering movement of naive_wander_m for naive_duration_s.
//   Guided practice therefore sharpens the memory (the running mean averages the perception
//   errors out) and the motor noise, so unguided attempts score higher with practice, and
//   eyes-open practice gives a better memory than eyes-closed practice.
//
// Profiles (NoviceProfileByName): seven named ones for the paper's seven novices, each also
// varied by the seed of sim:novice:<profile>:<seed>.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "devices/hand.h"
#include "devices/smooth_noise.h"

namespace hst::dev {

// clang-format off
struct NoviceProfile {
  std::string name = "average";
  double hand_stiffness_N_per_m = 250.0;   // how firmly the grip is held
  double hand_damping_Ns_per_m = 4.0;
  double reaction_delay_s = 0.12;          // felt motion is acted on this late
  double follow_time_constant_s = 0.15;    // how quickly x goes where the grip is taken
  double anticipation = 0.8;               // fraction of the lag (delay + time constant) made up
                                           // by extrapolating the felt velocity
  double lead_with_memory = 0.5;           // most weight on its own memory while guided
  double learning_rate_floor = 0.2;        // the memory update weight never falls below this
  double perception_noise_open_m = 0.003;  // RMS error of one remembered path, eyes open
  double perception_noise_closed_m = 0.006;  // eyes closed
  double timing_noise_open = 0.05;         // relative error of one remembered duration, eyes open
  double timing_noise_closed = 0.09;       // eyes closed
  double motor_noise_m = 0.006;            // RMS drift of an unguided attempt before practice
  double motor_noise_floor_m = 0.0015;     // what practice cannot remove
  double practice_constant = 4.0;          // trials over which motor noise falls by e
  double eyes_closed_motor_factor = 1.4;   // unguided attempts drift more with eyes closed
  double execution_timing_noise = 0.04;    // relative duration error of one attempt
  double tremor_m = 0.0003;                // physiological tremor amplitude
  double tremor_Hz = 9.0;
  double naive_wander_m = 0.015;           // an attempt before any practice: RMS of the wandering
  double naive_duration_s = 3.0;
};
// clang-format on

// the seven named profiles: average, quick, slow, shaky, stiff, relaxed, visual
const std::vector<NoviceProfile>& NoviceProfiles();
// the profile of that name; false when there is none
bool NoviceProfileByName(const std::string& name, NoviceProfile* profile);

class NoviceHand : public Hand {
 public:
  static constexpr int kKnots = 100;              // memory resolution over the movement's phase
  static constexpr double kSensePeriod_s = 0.005; // proprioceptive sampling while guided

  NoviceHand(const NoviceProfile& profile, std::uint64_t seed);

  const char* kind() const override { return "novice"; }
  void Reset(const Eigen::Vector3d& p_D_m) override;
  HandCoupling Update(const GripSense& grip, double dt_s) override;
  // kSetCondition (eyes open/closed), kPerform (an unguided attempt), kCue (from the loop)
  void Apply(const OperatorCommand& command) override;
  bool busy() const override { return mode_ != Mode::kYielding; }

  const NoviceProfile& profile() const { return profile_; }
  int practice_trials() const { return practice_trials_; }  // guided movements learned from
  int attempts() const { return attempts_; }                 // unguided attempts finished
  bool eyes_open() const { return eyes_open_; }
  double remembered_duration_s() const { return memory_duration_s_; }
  const std::array<Eigen::Vector3d, kKnots>& memory() const { return memory_; }
  // the motor drift RMS an attempt would have now
  double MotorNoise() const;

 private:
  enum class Mode { kYielding, kApproach, kPause, kPerform, kRelease };

  void Learn();
  void BeginAttempt();
  Eigen::Vector3d Remembered(double s) const;  // memory at phase s in [0, 1]
  Eigen::Vector3d DelayedGrip(double t_s, Eigen::Vector3d* velocity) const;

  NoviceProfile profile_;
  std::mt19937_64 rng_;
  bool eyes_open_ = true;

  // memory of the practised movement
  std::array<Eigen::Vector3d, kKnots> memory_{};
  double memory_duration_s_ = 0.0;
  int practice_trials_ = 0;
  int attempts_ = 0;

  // sensing while guided
  bool following_ = false;                      // between kFollowStarted and kFollowEnded
  double follow_start_s_ = 0.0;
  double next_sense_s_ = 0.0;
  std::vector<Eigen::Vector3d> sensed_;         // reserved at construction; never grows past it

  // delayed proprioception: a ring of grip samples, one per tick
  struct GripSample {
    double t_s = 0.0;
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  };
  std::array<GripSample, 1024> felt_{};
  std::size_t felt_head_ = 0, felt_size_ = 0;

  // the hand
  Mode mode_ = Mode::kYielding;
  double t_s_ = 0.0;
  double mode_start_s_ = 0.0;
  Eigen::Vector3d x_D_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d from_D_m_ = Eigen::Vector3d::Zero();
  double attempt_duration_s_ = 0.0;
  bool naive_attempt_ = false;
  SmoothNoise3 drift_;                           // this attempt's motor drift
  double tremor_phase_ = 0.0;
};

}  // namespace hst::dev
