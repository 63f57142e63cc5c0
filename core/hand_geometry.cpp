#include "core/hand_geometry.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace hst::core {

Eigen::Vector2d FingerJoints(const HandJoints& q, int finger) {
  HST_ASSERT((finger == 0 || finger == 1) && "a hand has fingers 0 and 1");
  return q.segment<2>(2 * finger);
}

Eigen::Vector2d TipPosition(const HandGeometry& hand, const HandJoints& q, int finger) {
  return FingertipPosition(hand.fingers[finger], FingerJoints(q, finger));
}

Eigen::Vector2d PolarPoint(const HandGeometry& hand, double rho_m, double theta_rad) {
  return hand.disk_center_W_m + rho_m * Eigen::Vector2d(std::cos(theta_rad), std::sin(theta_rad));
}

double PolarAngle(const HandGeometry& hand, const Eigen::Vector2d& p_W_m) {
  const Eigen::Vector2d d = p_W_m - hand.disk_center_W_m;
  return std::atan2(d.y(), d.x());
}

ContactFrame ContactFrameAt(const HandGeometry& hand, const Eigen::Vector2d& tip_W_m) {
  Eigen::Vector2d radial = tip_W_m - hand.disk_center_W_m;
  const double n = radial.norm();
  // a tip exactly on the axis has no frame; any unit pair keeps the controller finite
  radial = n > 1e-9 ? Eigen::Vector2d(radial / n) : Eigen::Vector2d(1.0, 0.0);
  ContactFrame frame;
  frame.normal_in = -radial;
  frame.tangent_cw = Eigen::Vector2d(radial.y(), -radial.x());
  return frame;
}

Eigen::Vector2d ContactToWorld(const ContactFrame& frame, double normal_N, double tangential_N) {
  return normal_N * frame.normal_in + tangential_N * frame.tangent_cw;
}

Eigen::Vector2d WorldToContact(const ContactFrame& frame, const Eigen::Vector2d& f_W_N) {
  return Eigen::Vector2d(frame.normal_in.dot(f_W_N), frame.tangent_cw.dot(f_W_N));
}

bool HandInverseKinematics(const HandGeometry& hand, const std::array<double, 2>& rho_m,
                           const std::array<double, 2>& theta_rad, HandJoints* q) {
  for (int f = 0; f < 2; ++f) {
    const auto qf = FingerInverseKinematics(hand.fingers[f], PolarPoint(hand, rho_m[f], theta_rad[f]));
    if (!qf) return false;
    q->segment<2>(2 * f) = *qf;
  }
  return true;
}

RollingContact::RollingContact(const HandGeometry& hand, int finger, double theta0_rad,
                               double phi0_rad)
    : hand_(hand), finger_(finger), theta0_rad_(theta0_rad), phi0_rad_(phi0_rad) {
  HST_ASSERT((finger == 0 || finger == 1) && "a hand has fingers 0 and 1");
  const auto q0 = FingerInverseKinematics(hand.fingers[finger],
                                          PolarPoint(hand, hand.contact_radius_m(), theta0_rad));
  HST_ASSERT(q0 && "the rolling start pose must be reachable");
  beta0_rad_ = LinkTwoAngle(*q0);
  g0_ = G(theta0_rad);
  HST_ASSERT(std::isfinite(g0_) && "the rolling start pose must be reachable");
}

double RollingContact::G(double theta_rad) const {
  const auto q = FingerInverseKinematics(hand_.fingers[finger_],
                                         PolarPoint(hand_, hand_.contact_radius_m(), theta_rad));
  if (!q) return std::numeric_limits<double>::quiet_NaN();
  // beta unwrapped near its start value: along one rolling arc link 2 turns far less than a half turn
  double beta = LinkTwoAngle(*q);
  if (std::isfinite(beta0_rad_)) beta += 2.0 * M_PI * std::round((beta0_rad_ - beta) / (2.0 * M_PI));
  return hand_.contact_radius_m() * theta_rad - hand_.tip_radius_m * beta;
}

double RollingContact::TipAngleFor(double phi_rad) const {
  const double target = g0_ - hand_.disk_radius_m * (phi_rad - phi0_rad_);
  // Newton from the rigid-contact guess, with a numeric slope; g is smooth and dg/dtheta is
  // close to R on the reachable arc, so a few iterations reach machine precision
  double theta = theta0_rad_ - (phi_rad - phi0_rad_);
  for (int it = 0; it < 30; ++it) {
    const double g = G(theta);
    if (!std::isfinite(g)) return std::numeric_limits<double>::quiet_NaN();
    const double h = 1e-6;
    const double slope = (G(theta + h) - G(theta - h)) / (2.0 * h);
    if (!std::isfinite(slope) || std::abs(slope) < 1e-9) return std::numeric_limits<double>::quiet_NaN();
    const double step = (g - target) / slope;
    theta -= step;
    if (std::abs(step) < 1e-13) break;
  }
  return theta;
}

}  // namespace hst::core
