// A simulated Novint Falcon: what every workflow runs on when no Falcon is attached.
//
// Physics: the grip is a damped point mass (0.15 kg, viscous friction) in the Falcon's ~10 cm
// workspace cube (4 in, H3D wiki), with stiff end-stop walls, integrated with semi-implicit Euler
// sub-steps (0.1 ms) between servo ticks. Forces on it: the motors (the last WriteForce, held
// until the next, saturated by norm at 8.9 N, dropped by a device-side watchdog when the host
// stops writing), the end stops, friction, and a simulated hand (devices/hand.h) through its
// spring-damper. Gravity is left out (the grip is assumed balanced).
//
// What the host reads is what a real driver delivers: the position quantised to the encoder
// resolution (400 dpi, about 0.064 mm), a velocity estimated from those positions by a low-passed
// finite difference, and the grip buttons the hand presses.
//
// Injectable faults: transport latency and jitter (samples come from the past), dropped samples,
// unplug, a stall of the reading thread (real-time runs; in virtual time a large Step models a
// stall), and a broken encoder (NaN position).
//
// Time: the servo loop's BeginTick(now) advances the physics to `now`, so the same device runs in
// virtual time (Step) and in real time (Start). Deterministic for a given seed and step sequence.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "devices/hand.h"
#include "devices/haptic_device.h"

namespace hst::dev {

// clang-format off
struct SimulatedFaults {
  double latency_s = 0.0;                // samples reach the host this late
  double jitter_s = 0.0;                 // plus a uniform random extra delay in [0, jitter_s]
  double drop_probability = 0.0;         // chance that a Read delivers no sample
  double unplug_at_s = -1.0;             // the device disappears at this loop time (< 0: never)
  double stall_at_s = -1.0;              // the first Read after this time blocks for stall_s (< 0: never)
  double stall_s = 0.0;
  double nan_at_s = -1.0;                // the encoder reports NaN from this time on (< 0: never)
};

struct SimulatedFalconOptions {
  double grip_mass_kg = 0.15;            // effective moving mass at the grip
  double friction_Ns_per_m = 1.5;        // viscous friction of the mechanism
  double half_extent_m = 0.0508;         // half the workspace cube's edge (4 in cube)
  double end_stop_stiffness_N_per_m = 20000.0;  // mechanical end stops
  double end_stop_damping_Ns_per_m = 40.0;
  double encoder_resolution_m = 6.35e-5; // 400 dpi
  double velocity_cutoff_Hz = 50.0;      // low-pass of the driver's velocity estimate
  double motor_max_force_N = 8.9;        // saturation of the motors ("> 8.9 N", H3D wiki)
  double reported_max_force_N = 8.0;     // the limit the spec reports (CHAI3D's Falcon value)
  double substep_s = 1e-4;               // physics sub-step
  double watchdog_s = 0.02;              // motors drop to zero when not written for this long
  double homing_s = 0.0;                 // health is kHoming for this long after Open
  Eigen::Vector3d start_D_m = Eigen::Vector3d::Zero();  // grip position at Open
  std::uint64_t seed = 1;                // jitter and drops
  SimulatedFaults faults;
};
// clang-format on

class SimulatedFalcon : public HapticDevice {
 public:
  // hand: the simulated person holding the grip (nullptr: nobody, the grip moves freely)
  explicit SimulatedFalcon(const SimulatedFalconOptions& options = {}, std::unique_ptr<Hand> hand = nullptr);

  bool Open(std::string* error) override;
  void Close() override;
  DeviceSpec Spec() const override;
  void BeginTick(double now_s) override;
  bool Read(DeviceState* state) override;
  void WriteForce(const Eigen::Vector3d& f_D_N) override;
  void ApplyOperatorCommand(const OperatorCommand& command) override;

  // inspection (servo thread, or when no loop is running)
  Hand* hand() const { return hand_.get(); }
  const Eigen::Vector3d& true_position_D_m() const { return p_D_m_; }
  const Eigen::Vector3d& true_velocity_D_m_per_s() const { return v_D_m_per_s_; }
  const Eigen::Vector3d& motor_force_D_N() const { return f_motor_D_N_; }
  const SimulatedFalconOptions& options() const { return options_; }
  // change the injected faults (between ticks)
  void SetFaults(const SimulatedFaults& faults) { options_.faults = faults; }

 private:
  // clang-format off
  struct HistoryEntry {
    double t_s = 0.0;
    Eigen::Vector3d p_D_m = Eigen::Vector3d::Zero();
    std::uint32_t buttons = 0;
  };
  // clang-format on

  void Integrate(double dt_s, const HandCoupling& hand);
  HistoryEntry SampleAt(double t_s) const;

  SimulatedFalconOptions options_;
  std::unique_ptr<Hand> hand_;
  std::mt19937_64 rng_;
  bool open_ = false;
  bool unplugged_ = false;
  bool stalled_ = false;

  // clang-format off
  double sim_t_s_ = 0.0;                 // physics time, s
  double clock_offset_s_ = 0.0;          // added to the loop's clock (a second loop starts from 0)
  Eigen::Vector3d p_D_m_ = Eigen::Vector3d::Zero();       // true grip position
  Eigen::Vector3d v_D_m_per_s_ = Eigen::Vector3d::Zero(); // true grip velocity
  Eigen::Vector3d f_motor_D_N_ = Eigen::Vector3d::Zero(); // motor force being applied
  double last_write_s_ = 0.0;            // physics time of the last WriteForce
  std::uint32_t buttons_ = 0;            // buttons the hand holds this tick

  std::vector<HistoryEntry> history_;    // ring of true states, one per tick (latency, jitter)
  std::size_t history_head_ = 0;         // next slot to write
  std::size_t history_size_ = 0;

  bool has_reported_ = false;            // a sample was delivered before
  double reported_t_s_ = 0.0;            // time of the last delivered sample
  Eigen::Vector3d reported_p_D_m_ = Eigen::Vector3d::Zero();   // its quantised position
  Eigen::Vector3d velocity_estimate_ = Eigen::Vector3d::Zero(); // driver-side velocity estimate
  // clang-format on
};

}  // namespace hst::dev
