// Kinematics of one planar two-link finger (thesis ch. 2.4, eqs. 2.22-2.25).
//
// Joint angles are counter-clockwise about +z: q(0) is link 1's absolute angle from +x, q(1) is
// link 2's angle relative to link 1. The fingertip is the end of link 2.
#pragma once

#include <Eigen/Core>
#include <optional>

namespace hst::core {

// clang-format off
struct PlanarFinger {
  Eigen::Vector2d base_W_m{0.0, 0.0};  // joint-1 axis in the world plane, metres
  double l1_m = 0.10;                  // link 1 length, metres
  double l2_m = 0.10;                  // link 2 length, metres
  double elbow_sign = 1.0;             // +1: q(1) > 0 (elbow clockwise of the base-tip line), -1: q(1) < 0
};
// clang-format on

// fingertip position in the world plane (eq. 2.22)
Eigen::Vector2d FingertipPosition(const PlanarFinger& finger, const Eigen::Vector2d& q_rad);

// d(tip)/dq (eq. 2.24); the joint torques that make the tip push with force F are J^T F (eq. 2.25)
Eigen::Matrix2d FingerJacobian(const PlanarFinger& finger, const Eigen::Vector2d& q_rad);

// absolute angle of link 2 (q1 + q2): the orientation of everything fixed to the tip
inline double LinkTwoAngle(const Eigen::Vector2d& q_rad) { return q_rad(0) + q_rad(1); }

// joint angles that put the tip at p (eq. 2.23) on the finger's elbow branch; nullopt when p is
// out of reach (farther than l1 + l2 or nearer than |l1 - l2|)
std::optional<Eigen::Vector2d> FingerInverseKinematics(const PlanarFinger& finger,
                                                       const Eigen::Vector2d& p_W_m);

}  // namespace hst::core
