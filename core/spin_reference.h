// A sampled reference motion for the hand: joint angles and tip forces over time, with the phase
// boundaries of the motion. The scripted expert plans one of these, and every learned profile
// (GMM/GMR, GMM+DTW/GMR, HMM/GMRa) is one; the controller follows it through eq. 4.1.
#pragma once

#include <Eigen/Core>

#include "core/hand_geometry.h"
#include "core/spin_params.h"

namespace hst::core {

// clang-format off
// what the torque law tracks at one control step
struct HandReference {
  HandJoints q_rad = HandJoints::Zero();             // theta_d
  HandJoints qdot_rad_per_s = HandJoints::Zero();    // theta_dot_d
  TipForces f_N = TipForces::Zero();                 // F_d as (fn1, ft1, fn2, ft2), contact frame
  double kd_scale[2] = {1.0, 1.0};                   // per finger K_D multiplier (catch hold)
};

struct ReferenceProfile {
  double t0_s = 0.0;                                 // time of the first sample
  double dt_s = 0.001;                               // sample period
  Eigen::MatrixXd q_rad;                             // joint angles                    (T x 4)
  Eigen::MatrixXd qdot_rad_per_s;                    // their rates (central differences) (T x 4)
  Eigen::MatrixXd f_N;                               // tip forces fn1 ft1 fn2 ft2        (T x 4)
  SpinTimeline timeline;                             // phase boundaries of this motion

  int samples() const { return static_cast<int>(q_rad.rows()); }
  double end_s() const { return t0_s + dt_s * (samples() - 1); }
  // the reference at time t, linearly interpolated; before the first sample the first pose at
  // rest, after the last the last pose at rest, both without force
  HandReference At(double t_s) const;
};
// clang-format on

// a profile from sampled angles and forces; rates by central differences (one-sided at the ends)
ReferenceProfile MakeReferenceProfile(double t0_s, double dt_s, const Eigen::MatrixXd& q_rad,
                                      const Eigen::MatrixXd& f_N, const SpinTimeline& timeline);

}  // namespace hst::core
