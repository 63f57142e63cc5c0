// The two-finger hand around the disk: geometry, the tip's contact frame on the disk, and the
// no-slip rolling relation that lets a fingertip turn the disk by a chosen angle.
//
// Angle conventions (see assets/spinning/hand_disk.xml):
//   - disk angle phi: clockwise positive seen from above (the thesis' spin direction)
//   - tip polar angle theta about the disk centre, link angles, joint angles: counter-clockwise
//   - hand joint vector q = (q11, q12, q21, q22): finger 1 (left) then finger 2 (right)
//   - tip forces in the contact frame: (normal, tangential) = (pressing into the disk, pushing the
//     rim clockwise), i.e. the force the tip applies on the disk
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>

#include "core/finger_kinematics.h"

namespace hst::core {

using HandJoints = Eigen::Matrix<double, 4, 1>;  // (q11, q12, q21, q22)
using TipForces = Eigen::Matrix<double, 4, 1>;   // (fn1, ft1, fn2, ft2), newtons

// clang-format off
struct HandGeometry {
  std::array<PlanarFinger, 2> fingers;        // finger 1 (left), finger 2 (right)
  Eigen::Vector2d disk_center_W_m{0.0, 0.0};  // hinge axis in the plane, metres
  double disk_radius_m = 0.10;                // R, metres
  double tip_radius_m = 0.012;                // r_tip, metres
  double disk_inertia_kg_m2 = 0.057;          // I_zz about the hinge

  // tip-centre distance from the disk centre when touching: R + r_tip
  double contact_radius_m() const { return disk_radius_m + tip_radius_m; }
};

// the inward normal and the clockwise tangent of the disk at a tip
struct ContactFrame {
  Eigen::Vector2d normal_in;                  // unit, from the tip towards the disk centre
  Eigen::Vector2d tangent_cw;                 // unit, the rim's clockwise direction at the tip
};
// clang-format on

Eigen::Vector2d FingerJoints(const HandJoints& q, int finger);  // the 2 joints of finger 0 or 1
Eigen::Vector2d TipPosition(const HandGeometry& hand, const HandJoints& q, int finger);

// tip centre at polar angle theta (ccw) and distance rho from the disk centre
Eigen::Vector2d PolarPoint(const HandGeometry& hand, double rho_m, double theta_rad);
// polar angle (ccw, in (-pi, pi]) of a point about the disk centre
double PolarAngle(const HandGeometry& hand, const Eigen::Vector2d& p_W_m);

ContactFrame ContactFrameAt(const HandGeometry& hand, const Eigen::Vector2d& tip_W_m);
// world force of the tip on the disk from its (normal, tangential) components, and back
Eigen::Vector2d ContactToWorld(const ContactFrame& frame, double normal_N, double tangential_N);
Eigen::Vector2d WorldToContact(const ContactFrame& frame, const Eigen::Vector2d& f_W_N);

// joint angles putting both tips at polar angles theta (ccw) and distance rho; false when a tip
// is out of reach
bool HandInverseKinematics(const HandGeometry& hand, const std::array<double, 2>& rho_m,
                           const std::array<double, 2>& theta_rad, HandJoints* q);

// No-slip rolling of a tip on the rim (tip at rho = R + r_tip): a contact-point velocity match
// gives R dphi_ccw = rho dtheta - r_tip dbeta, with beta the tip's own (link-2) angle. For a
// clockwise disk angle phi that is g(theta) = rho theta - r_tip beta(theta) = g(theta0) - R (phi -
// phi0). Solving it gives the tip angle that turns the disk by a wanted angle without slipping;
// without it the disk turns ~1.3x the tip angle and the two fingers fight each other.
class RollingContact {
 public:
  // the tip starts at polar angle theta0 while the disk is at phi0 (clockwise)
  RollingContact(const HandGeometry& hand, int finger, double theta0_rad, double phi0_rad);
  // tip polar angle (ccw) when the disk is at phi (clockwise); NaN when the pose is unreachable
  double TipAngleFor(double phi_rad) const;

 private:
  double G(double theta_rad) const;  // rho theta - r_tip beta(theta), NaN when unreachable

  HandGeometry hand_;
  int finger_;
  double theta0_rad_;
  double phi0_rad_;
  double beta0_rad_ = std::numeric_limits<double>::quiet_NaN();  // link-2 angle at the start
  double g0_ = 0.0;
};

}  // namespace hst::core
