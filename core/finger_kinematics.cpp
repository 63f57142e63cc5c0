#include "core/finger_kinematics.h"

#include <algorithm>
#include <cmath>

namespace hst::core {

Eigen::Vector2d FingertipPosition(const PlanarFinger& finger, const Eigen::Vector2d& q_rad) {
  const double a1 = q_rad(0), a12 = q_rad(0) + q_rad(1);
  return finger.base_W_m + Eigen::Vector2d(finger.l1_m * std::cos(a1) + finger.l2_m * std::cos(a12),
                                           finger.l1_m * std::sin(a1) + finger.l2_m * std::sin(a12));
}

Eigen::Matrix2d FingerJacobian(const PlanarFinger& finger, const Eigen::Vector2d& q_rad) {
  const double a1 = q_rad(0), a12 = q_rad(0) + q_rad(1);
  const double s1 = std::sin(a1), c1 = std::cos(a1), s12 = std::sin(a12), c12 = std::cos(a12);
  Eigen::Matrix2d J;
  J << -finger.l1_m * s1 - finger.l2_m * s12, -finger.l2_m * s12,
        finger.l1_m * c1 + finger.l2_m * c12,  finger.l2_m * c12;
  return J;
}

std::optional<Eigen::Vector2d> FingerInverseKinematics(const PlanarFinger& finger,
                                                       const Eigen::Vector2d& p_W_m) {
  const Eigen::Vector2d d = p_W_m - finger.base_W_m;
  const double r2 = d.squaredNorm();
  const double l1 = finger.l1_m, l2 = finger.l2_m;
  const double r = std::sqrt(r2);
  // a tiny tolerance so a pose exactly at full stretch (r = l1 + l2) still solves
  if (r > l1 + l2 + 1e-12 || r < std::abs(l1 - l2) - 1e-12 || r == 0.0) return std::nullopt;
  // law of cosines for the elbow, then the shoulder from the base-tip direction (eq. 2.23)
  const double c2 = std::clamp((r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0);
  const double q2 = finger.elbow_sign * std::acos(c2);
  const double q1 = std::atan2(d.y(), d.x()) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
  return Eigen::Vector2d(q1, q2);
}

}  // namespace hst::core
