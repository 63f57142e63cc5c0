#include "devices/novice_hand.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace hst::dev {

namespace {

constexpr double kApproach_s = 1.0;     // moving to the remembered start before an attempt
constexpr double kPause_s = 0.35;       // still at the start (plus the reaction delay)
constexpr double kButtonLead_s = 0.15;  // record button down this long before moving
constexpr double kRelease_s = 0.15;     // and up this long after
constexpr std::uint32_t kRecordButton = 0x4;
constexpr double kFeltPull_N = 0.5;     // from this pull on, the hand fully anticipates being moved

double MinimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

std::vector<NoviceProfile> MakeProfiles() {
  std::vector<NoviceProfile> profiles;
  NoviceProfile average;  // the defaults
  profiles.push_back(average);

  NoviceProfile quick = average;  // learns fast and precisely
  quick.name = "quick";
  quick.learning_rate_floor = 0.3;
  quick.perception_noise_open_m = 0.002;
  quick.perception_noise_closed_m = 0.0045;
  quick.motor_noise_m = 0.005;
  quick.motor_noise_floor_m = 0.001;
  quick.practice_constant = 2.5;
  quick.reaction_delay_s = 0.10;
  profiles.push_back(quick);

  NoviceProfile slow = average;  // learns slowly, keeps more noise
  slow.name = "slow";
  slow.learning_rate_floor = 0.12;
  slow.perception_noise_open_m = 0.004;
  slow.perception_noise_closed_m = 0.008;
  slow.motor_noise_m = 0.008;
  slow.motor_noise_floor_m = 0.0025;
  slow.practice_constant = 7.0;
  slow.reaction_delay_s = 0.16;
  profiles.push_back(slow);

  NoviceProfile shaky = average;  // strong tremor, more drift
  shaky.name = "shaky";
  shaky.tremor_m = 0.0008;
  shaky.tremor_Hz = 8.0;
  shaky.motor_noise_m = 0.007;
  shaky.motor_noise_floor_m = 0.0025;
  profiles.push_back(shaky);

  NoviceProfile stiff = average;  // holds tight, yields late: resists the guidance
  stiff.name = "stiff";
  stiff.hand_stiffness_N_per_m = 350.0;
  stiff.hand_damping_Ns_per_m = 6.0;
  stiff.reaction_delay_s = 0.14;
  stiff.follow_time_constant_s = 0.2;
  stiff.anticipation = 0.75;
  profiles.push_back(stiff);

  NoviceProfile relaxed = average;  // a light, compliant hold
  relaxed.name = "relaxed";
  relaxed.hand_stiffness_N_per_m = 150.0;
  relaxed.hand_damping_Ns_per_m = 2.5;
  relaxed.follow_time_constant_s = 0.10;
  relaxed.anticipation = 0.9;
  profiles.push_back(relaxed);

  NoviceProfile visual = average;  // relies on vision: much worse with eyes closed
  visual.name = "visual";
  visual.perception_noise_open_m = 0.0025;
  visual.perception_noise_closed_m = 0.009;
  visual.timing_noise_closed = 0.12;
  visual.eyes_closed_motor_factor = 1.8;
  profiles.push_back(visual);
  return profiles;
}

}  // namespace

const std::vector<NoviceProfile>& NoviceProfiles() {
  static const std::vector<NoviceProfile> profiles = MakeProfiles();
  return profiles;
}

bool NoviceProfileByName(const std::string& name, NoviceProfile* profile) {
  for (const NoviceProfile& p : NoviceProfiles()) {
    if (p.name == name) {
      *profile = p;
      return true;
    }
  }
  return false;
}

NoviceHand::NoviceHand(const NoviceProfile& profile, std::uint64_t seed) : profile_(profile), rng_(seed) {
  HST_ASSERT(profile.hand_stiffness_N_per_m > 0 && profile.follow_time_constant_s > 0 &&
             profile.reaction_delay_s >= 0 && profile.reaction_delay_s < 0.9 && profile.practice_constant > 0 &&
             "novice profile: positive stiffness, time constant and practice constant, delay under 0.9 s");
  sensed_.reserve(static_cast<std::size_t>(120.0 / kSensePeriod_s));  // two minutes of guided movement
  std::uniform_real_distribution<double> phase(0.0, 2 * std::numbers::pi);
  tremor_phase_ = phase(rng_);
}

void NoviceHand::Reset(const Eigen::Vector3d& p_D_m) {
  x_D_m_ = p_D_m;
  mode_ = Mode::kYielding;
  t_s_ = 0.0;
  following_ = false;
  felt_size_ = 0;
  felt_head_ = 0;
}

double NoviceHand::MotorNoise() const {
  const NoviceProfile& p = profile_;
  return p.motor_noise_floor_m +
         (p.motor_noise_m - p.motor_noise_floor_m) * std::exp(-practice_trials_ / p.practice_constant);
}

Eigen::Vector3d NoviceHand::Remembered(double s) const {
  const double u = std::clamp(s, 0.0, 1.0) * (kKnots - 1);
  const int i = std::min(static_cast<int>(u), kKnots - 2);
  const double f = u - i;
  return (1.0 - f) * memory_[i] + f * memory_[i + 1];
}

Eigen::Vector3d NoviceHand::DelayedGrip(double t_s, Eigen::Vector3d* velocity) const {
  // newest first, find the samples around t_s
  const std::size_t n = felt_.size();
  const std::size_t newest = (felt_head_ + n - 1) % n;
  const GripSample* later = &felt_[newest];
  for (std::size_t k = 1; k < felt_size_; ++k) {
    const GripSample& earlier = felt_[(newest + n - k) % n];
    if (earlier.t_s <= t_s) {
      const double span = later->t_s - earlier.t_s;
      const double f = span > 0 ? (t_s - earlier.t_s) / span : 1.0;
      *velocity = earlier.v + f * (later->v - earlier.v);
      return earlier.p + f * (later->p - earlier.p);
    }
    later = &earlier;
  }
  *velocity = later->v;
  return later->p;
}

void NoviceHand::Apply(const OperatorCommand& command) {
  switch (command.type) {
    case OperatorCommandType::kSetCondition: eyes_open_ = command.eyes_open; break;
    case OperatorCommandType::kPerform:
      if (mode_ == Mode::kYielding) BeginAttempt();
      break;
    case OperatorCommandType::kCue:
      switch (command.cue) {
        case OperatorCue::kFollowStarted:
          following_ = true;
          follow_start_s_ = t_s_;
          next_sense_s_ = t_s_;
          sensed_.clear();
          break;
        case OperatorCue::kFollowEnded:
          if (following_) Learn();
          following_ = false;
          break;
        case OperatorCue::kGuidanceStopped: following_ = false; break;  // an interrupted movement teaches nothing
        default: break;
      }
      break;
    default: break;
  }
}

void NoviceHand::Learn() {
  const std::size_t n = sensed_.size();
  const double duration_s = t_s_ - follow_start_s_;
  if (n < 20 || duration_s <= 0.1) return;
  const NoviceProfile& p = profile_;
  SmoothNoise3 perception;
  perception.Draw(eyes_open_ ? p.perception_noise_open_m : p.perception_noise_closed_m, rng_);
  std::normal_distribution<double> timing(0.0, eyes_open_ ? p.timing_noise_open : p.timing_noise_closed);
  const double alpha = std::max(1.0 / (practice_trials_ + 1), p.learning_rate_floor);
  for (int j = 0; j < kKnots; ++j) {
    const double s = static_cast<double>(j) / (kKnots - 1);
    const double u = s * static_cast<double>(n - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(u), n - 2);
    const double f = u - static_cast<double>(i);
    const Eigen::Vector3d observed = (1.0 - f) * sensed_[i] + f * sensed_[i + 1] + perception.At(s);
    memory_[j] = practice_trials_ == 0 ? observed : ((1.0 - alpha) * memory_[j] + alpha * observed).eval();
  }
  const double observed_duration = duration_s * std::max(0.3, 1.0 + timing(rng_));
  memory_duration_s_ =
      practice_trials_ == 0 ? observed_duration : (1.0 - alpha) * memory_duration_s_ + alpha * observed_duration;
  ++practice_trials_;
}

void NoviceHand::BeginAttempt() {
  from_D_m_ = x_D_m_;
  mode_start_s_ = t_s_;
  naive_attempt_ = practice_trials_ == 0;
  const NoviceProfile& p = profile_;
  if (naive_attempt_) {
    drift_.Draw(p.naive_wander_m, rng_);
    attempt_duration_s_ = p.naive_duration_s;
    mode_ = Mode::kPause;
    return;
  }
  drift_.Draw(MotorNoise() * (eyes_open_ ? 1.0 : p.eyes_closed_motor_factor), rng_);
  std::normal_distribution<double> timing(0.0, p.execution_timing_noise);
  attempt_duration_s_ = memory_duration_s_ * std::max(0.5, 1.0 + timing(rng_));
  mode_ = Mode::kApproach;
}

HandCoupling NoviceHand::Update(const GripSense& grip, double dt_s) {
  const NoviceProfile& p = profile_;
  t_s_ += dt_s;
  GripSample& felt = felt_[felt_head_];
  felt.t_s = t_s_;
  felt.p = grip.p_D_m;
  felt.v = grip.v_D_m_per_s;
  felt_head_ = (felt_head_ + 1) % felt_.size();
  felt_size_ = std::min(felt_size_ + 1, felt_.size());

  const Eigen::Vector3d x_before = x_D_m_;
  const double in_mode = t_s_ - mode_start_s_;
  std::uint32_t buttons = 0;
  auto enter = [&](Mode mode) {
    mode_ = mode;
    mode_start_s_ = t_s_;
  };
  // where an attempt starts and goes: the memory plus this attempt's drift (naive: a wander)
  auto attempt_at = [&](double s) -> Eigen::Vector3d {
    if (naive_attempt_) return from_D_m_ + drift_.At(s) - drift_.At(0.0);
    return Remembered(s) + drift_.At(s);
  };

  switch (mode_) {
    case Mode::kYielding: {
      Eigen::Vector3d v_felt;
      const double d = p.reaction_delay_s;
      // extrapolate along the felt velocity to make up part of the lag (delay + own time constant),
      // but only while the device is felt pulling: a hand left alone does not run on
      const Eigen::Vector3d p_felt = DelayedGrip(t_s_ - d, &v_felt);
      const double pull = std::min(1.0, p.hand_stiffness_N_per_m * (grip.p_D_m - x_D_m_).norm() / kFeltPull_N);
      Eigen::Vector3d target = p_felt + pull * p.anticipation * (d + p.follow_time_constant_s) * v_felt;
      if (following_ && practice_trials_ > 0 && memory_duration_s_ > 0) {
        const double w = p.lead_with_memory * (1.0 - std::exp(-practice_trials_ / p.practice_constant));
        target = (1.0 - w) * target + w * Remembered((t_s_ - follow_start_s_) / memory_duration_s_);
      }
      x_D_m_ += (1.0 - std::exp(-dt_s / p.follow_time_constant_s)) * (target - x_D_m_);
      if (following_ && t_s_ >= next_sense_s_) {
        if (sensed_.size() < sensed_.capacity()) sensed_.push_back(grip.p_D_m);
        next_sense_s_ += kSensePeriod_s;
      }
      break;
    }
    case Mode::kApproach:
      x_D_m_ = from_D_m_ + MinimumJerk(in_mode / kApproach_s) * (attempt_at(0.0) - from_D_m_);
      if (in_mode >= kApproach_s) enter(Mode::kPause);
      break;
    case Mode::kPause: {
      const double pause_s = kPause_s + p.reaction_delay_s;
      x_D_m_ = attempt_at(0.0);
      if (in_mode >= pause_s - kButtonLead_s) buttons = kRecordButton;
      if (in_mode >= pause_s) enter(Mode::kPerform);
      break;
    }
    case Mode::kPerform: {
      buttons = kRecordButton;
      const double s = in_mode / attempt_duration_s_;
      const double w = 2 * std::numbers::pi * p.tremor_Hz * t_s_ + tremor_phase_;
      const Eigen::Vector3d tremor = p.tremor_m * Eigen::Vector3d(std::sin(w), std::sin(w + 2.1), std::sin(w + 4.2));
      x_D_m_ = attempt_at(s) + tremor;
      if (in_mode >= attempt_duration_s_) enter(Mode::kRelease);
      break;
    }
    case Mode::kRelease:
      if (in_mode < kRelease_s) {
        buttons = kRecordButton;
      } else {
        mode_ = Mode::kYielding;
        ++attempts_;
      }
      break;
  }

  HandCoupling c;
  c.x_D_m = x_before;
  c.v_D_m_per_s = (x_D_m_ - x_before) / dt_s;
  c.stiffness_N_per_m = p.hand_stiffness_N_per_m;
  c.damping_Ns_per_m = p.hand_damping_Ns_per_m;
  c.buttons = buttons;
  return c;
}

}  // namespace hst::dev
