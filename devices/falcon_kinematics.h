// Kinematics of the Novint Falcon, a 3-leg delta (R.E. Stamper's parallel manipulator), in
// libnifalcon's device frame N (see devices/falcon_frames.h for N versus the project frame D).
//
// Model (derived here from the geometry). Constants: libnifalcon's include/falcon/core/
// FalconGeometry.h as it has stood since its commit 935a31e (2009-09-18) and still stands at
// f7c727a (2019). Until its commit 5ca9c0b (2009-06) c, r, s were 0.014, 0.037233758,
// -0.027330909; this file had copied those, which put every position 1.2 to 3.3 mm off.
// tests/devices/falcon_nifalcon_reference_test.cpp compares IK, FK and the Jacobian with numbers
// computed by libnifalcon's own code.
//
// Leg i is described in its own frame (u, v, w), obtained from N by a rotation phi_i about z
// and a shift (r, s):  u = cos(phi) x + sin(phi) y - r,  v = -sin(phi) x + cos(phi) y - s,  w = z.
// Its motor turns the thigh (length a) by theta1 in the u-w plane; the shin is a parallelogram
// of side b whose direction makes theta3 with v and whose u-w projection makes theta2 with u;
// d, e are the joint offsets at both ends, (c, f) the offset to the grip centre. The grip centre
// in leg coordinates is
//     u = a cos(theta1) + L cos(theta2) - c
//     v = b cos(theta3) - f                     with L = d + e + b sin(theta3)
//     w = a sin(theta1) + L sin(theta2)
// IK per leg: theta3 from v; then (u + c - a cos t1)^2 + (w - a sin t1)^2 = L^2 is a quadratic
// in tan(theta1 / 2) (the elbow-out root is the Falcon's); theta2 = atan2 of the remainder.
// The motor angles theta1 are the only sensed joints; FK inverts theta1(p) by Newton's method.
//
// Jacobians: G = d theta1 / d p (rad per m), analytic: row i is
//     (c2 s3, c3, s2 s3) / (a s3 sin(theta2 - theta1))  in leg coordinates, rotated back to N
// (the row orthogonal to d p / d theta2 and d p / d theta3). libnifalcon's jacobian() has s2 s2
// in the w entry, which is not the derivative of its own IK; the x and y entries agree with it.
// J = dp / d theta1 = G^-1 (m per rad). By virtual work tau . d theta = F . dp, the motor
// torques for a grip force F are tau = J^T F.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace hst::dev {

// clang-format off
struct FalconGeometry {
  double a = 0.060;                          // thigh length, m
  double b = 0.1025;                         // shin parallelogram side, m
  double c = 0.01443;                        // shin joint to grip centre, u component, m
  double d = 0.01125;                        // shin to grip joint offset, m
  double e = 0.01125;                        // thigh to shin joint offset, m
  double f = -0.025;                         // shin joint to grip centre, v component, m
  double r = 0.0400;                         // frame origin to leg base, u component, m
  double s = -0.02309;                       // frame origin to leg base, v component, m
  std::array<double, 3> phi_rad = {          // leg directions about z: 90, -30, -150 deg + 15 deg
      1.5707963267948966 + 0.2617993877991494,
      -0.5235987755982988 + 0.2617993877991494,
      -2.6179938779914944 + 0.2617993877991494};
};

// encoder model: 320-slot wheel, quadrature (x4), 14.25 mm motor shaft on a 110 mm arm drum;
// count 0 is 35 deg of arm angle (libnifalcon's FalconGeometry.h and getTheta in FalconKinematic.h)
struct FalconEncoderModel {
  double counts_per_rev_motor = 1280.0;      // 320 slots x 4
  double shaft_diameter_m = 0.01425;
  double drum_diameter_m = 0.110;
  double zero_angle_rad = 0.6108652381980153;  // 35 deg
  double RadPerCount() const;                // about 0.0364 deg
};

struct FalconArmAngles {
  double theta1_rad = 0.0;                   // motor (thigh) angle, the sensed joint
  double theta2_rad = 0.0;                   // shin direction in the u-w plane
  double theta3_rad = 0.0;                   // shin angle from the v axis
};

struct FalconIk {
  bool reachable = false;                    // false: outside the legs' reach (no NaN is returned)
  std::array<FalconArmAngles, 3> arm{};      // per leg
  Eigen::Vector3d Theta1() const { return {arm[0].theta1_rad, arm[1].theta1_rad, arm[2].theta1_rad}; }
};

struct FalconFkOptions {
  int max_iterations = 30;                   // Newton steps
  double tolerance_rad = 1e-10;              // max |theta1(p) - theta1| at convergence
  int max_halvings = 30;                     // line-search step halvings per iteration
};

struct FalconFk {
  Eigen::Vector3d p_N_m = Eigen::Vector3d::Zero();  // last iterate; trust it only when converged
  int iterations = 0;                        // Newton steps taken
  bool converged = false;
  double residual_rad = 0.0;                 // max |theta1(p) - theta1| at p_N_m
  const char* failure = "";                  // why not converged (static string)
};

struct FalconMotorCommands {
  Eigen::Vector3d requested = Eigen::Vector3d::Zero();  // -tau * 10000 before any limit
  std::array<std::int16_t, 3> command{};     // what goes into the packet
  bool saturated = false;                    // scaled down (same direction) to fit int16
  bool rejected = false;                     // non-finite torque: zero sent
  double scale = 1.0;                        // factor applied to requested
};
// clang-format on

// libnifalcon's torque scale: motor command = -(torque N·m) * 10000, unverified in physical units
inline constexpr double kFalconMotorCommandPerNm = 10000.0;
inline constexpr std::int16_t kFalconMaxMotorCommand = 32767;

const FalconGeometry& DefaultFalconGeometry();
const FalconEncoderModel& DefaultFalconEncoder();

// closed-form inverse kinematics of all three legs
FalconIk FalconInverseKinematics(const Eigen::Vector3d& p_N_m, const FalconGeometry& g = DefaultFalconGeometry());

// G = d theta1 / d p (rad per m) at a solved pose; false at a singular pose
bool FalconJointJacobian(const FalconIk& ik, Eigen::Matrix3d* G_rad_per_m,
                         const FalconGeometry& g = DefaultFalconGeometry());
// J = d p / d theta1 (m per rad) = G^-1; false at a singular pose or when p is out of reach
bool FalconJacobian(const Eigen::Vector3d& p_N_m, Eigen::Matrix3d* J_m_per_rad,
                    const FalconGeometry& g = DefaultFalconGeometry());

// position from the three motor angles by damped Newton (backtracking line search on the
// angle residual), starting at guess_p_N_m; reports iterations and convergence, never NaN
FalconFk FalconForwardKinematics(const Eigen::Vector3d& theta1_rad, const Eigen::Vector3d& guess_p_N_m,
                                 const FalconFkOptions& options = {},
                                 const FalconGeometry& g = DefaultFalconGeometry());

// tau = J^T F: motor torques (N·m) for the grip force f_N_N (N, frame N)
Eigen::Vector3d FalconTorques(const Eigen::Matrix3d& J_m_per_rad, const Eigen::Vector3d& f_N_N);

// motor commands = -tau * 10000, scaled down together when any exceeds int16 so the force
// keeps its direction, then clamped to +-32767 before packing (values never wrap)
FalconMotorCommands FalconMotorCommandsFromTorques(const Eigen::Vector3d& tau_Nm);
// the same limit applied to raw motor command values (diagnostics: `falcon encode --commands`)
FalconMotorCommands FalconLimitMotorCommands(const Eigen::Vector3d& requested);

// encoder counts <-> motor angle
double FalconEncoderToTheta(std::int32_t counts, const FalconEncoderModel& m = DefaultFalconEncoder());
// nearest count (not clamped to int16: the caller checks the range); 0 for a non-finite angle
std::int32_t FalconThetaToEncoder(double theta1_rad, const FalconEncoderModel& m = DefaultFalconEncoder());
Eigen::Vector3d FalconEncodersToTheta(const std::array<std::int16_t, 3>& counts,
                                      const FalconEncoderModel& m = DefaultFalconEncoder());

}  // namespace hst::dev
