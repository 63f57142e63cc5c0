#include "devices/simulated_falcon.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"

namespace hst::dev {

namespace {

constexpr std::size_t kHistory = 4096;  // ticks of true state kept: latency up to ~4 s at 1 kHz
constexpr double kMaxAdvance_s = 1.0;   // a longer gap (a debugger pause) integrates only 1 s

void SleepFor(double seconds) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(seconds);
  ts.tv_nsec = static_cast<long>((seconds - static_cast<double>(ts.tv_sec)) * 1e9);
  while (nanosleep(&ts, &ts) != 0) {
  }
}

}  // namespace

SimulatedFalcon::SimulatedFalcon(const SimulatedFalconOptions& options, std::unique_ptr<Hand> hand)
    : options_(options), hand_(std::move(hand)), rng_(options.seed), history_(kHistory) {
  HST_ASSERT(options.grip_mass_kg > 0 && options.substep_s > 0 && options.half_extent_m > 0 &&
             options.encoder_resolution_m >= 0 && options.velocity_cutoff_Hz > 0 &&
             "simulated Falcon: mass, sub-step, workspace and filter must be positive");
}

bool SimulatedFalcon::Open(std::string* /*error*/) {
  open_ = true;
  unplugged_ = false;
  stalled_ = false;
  sim_t_s_ = 0.0;
  clock_offset_s_ = 0.0;
  p_D_m_ = options_.start_D_m;
  v_D_m_per_s_.setZero();
  f_motor_D_N_.setZero();
  last_write_s_ = 0.0;
  buttons_ = 0;
  history_head_ = 0;
  history_size_ = 0;
  has_reported_ = false;
  velocity_estimate_.setZero();
  if (hand_) hand_->Reset(p_D_m_);
  HistoryEntry first;
  first.p_D_m = p_D_m_;
  history_[history_head_++] = first;
  history_size_ = 1;
  return true;
}

void SimulatedFalcon::Close() {
  f_motor_D_N_.setZero();
  open_ = false;
}

DeviceSpec SimulatedFalcon::Spec() const {
  DeviceSpec spec;
  spec.name = "Novint Falcon (simulated)";
  spec.workspace_min_D_m = Eigen::Vector3d::Constant(-options_.half_extent_m);
  spec.workspace_max_D_m = Eigen::Vector3d::Constant(options_.half_extent_m);
  spec.max_force_N = options_.reported_max_force_N;
  spec.max_stiffness_N_per_m = 3000.0;
  spec.max_damping_Ns_per_m = 20.0;
  spec.nominal_rate_Hz = 1000.0;
  return spec;
}

void SimulatedFalcon::Integrate(double dt_s, const HandCoupling& hand) {
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / options_.substep_s - 1e-9)));
  const double h = dt_s / n;
  // the device-side watchdog: a host that stopped writing gets no force
  const bool watchdog_ok = sim_t_s_ - last_write_s_ <= options_.watchdog_s;
  const Eigen::Vector3d f_motor = watchdog_ok ? f_motor_D_N_ : Eigen::Vector3d::Zero();
  const double half = options_.half_extent_m;
  for (int i = 0; i < n; ++i) {
    const double tau = i * h;
    Eigen::Vector3d f = f_motor - options_.friction_Ns_per_m * v_D_m_per_s_;
    if (hand.stiffness_N_per_m > 0 || hand.damping_Ns_per_m > 0) {
      f += hand.stiffness_N_per_m * (hand.x_D_m + hand.v_D_m_per_s * tau - p_D_m_) +
           hand.damping_Ns_per_m * (hand.v_D_m_per_s - v_D_m_per_s_);
    }
    // end stops push, never pull
    for (int a = 0; a < 3; ++a) {
      const double over = std::abs(p_D_m_[a]) - half;
      if (over > 0) {
        const double sign = p_D_m_[a] > 0 ? 1.0 : -1.0;
        const double push = options_.end_stop_stiffness_N_per_m * over +
                            options_.end_stop_damping_Ns_per_m * sign * v_D_m_per_s_[a];
        f[a] -= sign * std::max(push, 0.0);
      }
    }
    v_D_m_per_s_ += (h / options_.grip_mass_kg) * f;
    p_D_m_ += h * v_D_m_per_s_;
  }
}

void SimulatedFalcon::BeginTick(double now_s) {
  if (!open_ || unplugged_) return;
  // a device handed from one servo loop to another (a trainee session borrowing the app's
  // device) sees the new loop's clock start again from zero: carry on from the physics' own time
  // instead of freezing until the new clock catches up
  if (now_s + clock_offset_s_ < sim_t_s_) clock_offset_s_ = sim_t_s_ - now_s;
  now_s += clock_offset_s_;
  const SimulatedFaults& faults = options_.faults;
  if (faults.unplug_at_s >= 0 && now_s >= faults.unplug_at_s) {
    unplugged_ = true;
    f_motor_D_N_.setZero();
    return;
  }
  const double dt_s = std::min(now_s - sim_t_s_, kMaxAdvance_s);
  if (!(dt_s > 0)) return;
  HandCoupling coupling;
  if (hand_) {
    GripSense grip;
    grip.t_s = sim_t_s_;
    grip.p_D_m = p_D_m_;
    grip.v_D_m_per_s = v_D_m_per_s_;
    coupling = hand_->Update(grip, dt_s);
  }
  Integrate(dt_s, coupling);
  sim_t_s_ = now_s;
  buttons_ = coupling.buttons;

  HistoryEntry entry;
  entry.t_s = sim_t_s_;
  entry.p_D_m = p_D_m_;
  entry.buttons = buttons_;
  history_[history_head_] = entry;
  history_head_ = (history_head_ + 1) % kHistory;
  history_size_ = std::min(history_size_ + 1, kHistory);
}

SimulatedFalcon::HistoryEntry SimulatedFalcon::SampleAt(double t_s) const {
  // newest first: find the pair of entries around t_s and interpolate
  const std::size_t newest = (history_head_ + kHistory - 1) % kHistory;
  HistoryEntry later = history_[newest];
  if (t_s >= later.t_s) return later;
  for (std::size_t k = 1; k < history_size_; ++k) {
    const HistoryEntry& earlier = history_[(newest + kHistory - k) % kHistory];
    if (earlier.t_s <= t_s) {
      const double span = later.t_s - earlier.t_s;
      const double s = span > 0 ? (t_s - earlier.t_s) / span : 1.0;
      HistoryEntry out;
      out.t_s = t_s;
      out.p_D_m = earlier.p_D_m + s * (later.p_D_m - earlier.p_D_m);
      out.buttons = s < 0.5 ? earlier.buttons : later.buttons;
      return out;
    }
    later = earlier;
  }
  return later;  // older than the history: the oldest entry
}

bool SimulatedFalcon::Read(DeviceState* state) {
  if (!open_) {
    state->health = DeviceHealth::kClosed;
    return false;
  }
  if (unplugged_) {
    state->health = DeviceHealth::kFault;
    state->fault_reason = "the Falcon was unplugged (simulated)";
    return false;
  }
  const SimulatedFaults& faults = options_.faults;
  if (faults.stall_at_s >= 0 && !stalled_ && sim_t_s_ >= faults.stall_at_s) {
    stalled_ = true;
    SleepFor(faults.stall_s);
  }
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  if (faults.drop_probability > 0 && uniform(rng_) < faults.drop_probability) return false;

  double t_sample = sim_t_s_ - faults.latency_s;
  if (faults.jitter_s > 0) t_sample -= faults.jitter_s * uniform(rng_);
  const HistoryEntry entry = SampleAt(t_sample);

  // the driver's view: quantised position, filtered finite-difference velocity
  Eigen::Vector3d q = entry.p_D_m;
  const double res = options_.encoder_resolution_m;
  if (res > 0) q = (q / res).array().round().matrix() * res;
  if (has_reported_ && entry.t_s > reported_t_s_) {
    const double dt = entry.t_s - reported_t_s_;
    const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * options_.velocity_cutoff_Hz * dt);
    velocity_estimate_ += alpha * ((q - reported_p_D_m_) / dt - velocity_estimate_);
  }
  if (!has_reported_ || entry.t_s > reported_t_s_) {
    reported_t_s_ = entry.t_s;
    reported_p_D_m_ = q;
  }
  has_reported_ = true;
  if (faults.nan_at_s >= 0 && sim_t_s_ >= faults.nan_at_s) q.setConstant(std::numeric_limits<double>::quiet_NaN());

  state->t_s = entry.t_s;
  state->p_D_m = q;
  state->v_D_m_per_s = velocity_estimate_;
  state->buttons = entry.buttons;
  state->health = sim_t_s_ < options_.homing_s ? DeviceHealth::kHoming : DeviceHealth::kOk;
  state->fault_reason = "";
  return true;
}

void SimulatedFalcon::WriteForce(const Eigen::Vector3d& f_D_N) {
  if (!open_ || unplugged_) return;
  Eigen::Vector3d f = f_D_N.allFinite() ? f_D_N : Eigen::Vector3d::Zero();
  const double norm = f.norm();
  if (norm > options_.motor_max_force_N) f *= options_.motor_max_force_N / norm;
  f_motor_D_N_ = f;
  last_write_s_ = sim_t_s_;
}

void SimulatedFalcon::ApplyOperatorCommand(const OperatorCommand& command) {
  if (hand_) hand_->Apply(command);
}

}  // namespace hst::dev
