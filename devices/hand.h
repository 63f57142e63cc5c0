// A simulated person holding the simulated Falcon's grip.
//
// The hand is coupled to the grip through a spring-damper: the hand holds a point x (where it
// wants the grip) with its own stiffness and damping, and the force
//   f_hand = k (x + v_x tau - p) + b (v_x - v),   tau = time since the tick began,
// acts on the grip at every physics sub-step. Once per servo tick the hand decides where x goes
// (Update), from what it senses of the grip and the commands it was given. Implementations:
// MouseHand (the UI moves x), ExpertHand (performs recorded gestures), NoviceHand (follows
// guidance, learns, and tries on its own). Called on the servo thread: no allocation in Update.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "devices/operator_command.h"

namespace hst::dev {

// clang-format off
struct HandCoupling {
  Eigen::Vector3d x_D_m = Eigen::Vector3d::Zero();        // where the hand holds the grip, m
  Eigen::Vector3d v_D_m_per_s = Eigen::Vector3d::Zero();  // how that point moves during the tick, m/s
  double stiffness_N_per_m = 0.0;                         // hand-grip spring (0: hand let go)
  double damping_Ns_per_m = 0.0;                          // hand-grip damper
  std::uint32_t buttons = 0;                              // grip buttons the hand presses
};

struct GripSense {
  double t_s = 0.0;                                       // simulation time at the tick start, s
  Eigen::Vector3d p_D_m = Eigen::Vector3d::Zero();        // grip position, m
  Eigen::Vector3d v_D_m_per_s = Eigen::Vector3d::Zero();  // grip velocity, m/s
};
// clang-format on

class Hand {
 public:
  virtual ~Hand() = default;
  // short name for listings ("mouse", "expert", "novice")
  virtual const char* kind() const = 0;
  // the grip is at p_D_m and the hand takes hold of it there (device opened)
  virtual void Reset(const Eigen::Vector3d& p_D_m) = 0;
  // the coupling for the tick [t_s, t_s + dt_s), given the grip at the tick start
  virtual HandCoupling Update(const GripSense& grip, double dt_s) = 0;
  // a command from the application or a cue from the servo loop
  virtual void Apply(const OperatorCommand& /*command*/) {}
  // true while the hand is busy with a commanded movement (performing, approaching its start)
  virtual bool busy() const { return false; }
};

}  // namespace hst::dev
