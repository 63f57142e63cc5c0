#include "devices/falcon_kinematics.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace hst::dev {
namespace {

constexpr double kPi = 3.14159265358979323846;

// leg coordinates (u, v, w) of a point given in frame N
Eigen::Vector3d ToLeg(const Eigen::Vector3d& p, double phi, const FalconGeometry& g) {
  const double cp = std::cos(phi), sp = std::sin(phi);
  return {cp * p.x() + sp * p.y() - g.r, -sp * p.x() + cp * p.y() - g.s, p.z()};
}

// closed-form IK of one leg; false when the point is out of the leg's reach
bool SolveLeg(const Eigen::Vector3d& q, const FalconGeometry& g, FalconArmAngles* out) {
  const double pu = q.x(), pv = q.y(), pw = q.z();
  const double cos3 = (pv + g.f) / g.b;
  if (!(cos3 >= -1.0 && cos3 <= 1.0)) return false;  // also rejects NaN
  const double theta3 = std::acos(cos3);
  const double L = g.d + g.e + g.b * std::sin(theta3);

  // (pu + c - a cos t1)^2 + (pw - a sin t1)^2 = L^2 with t = tan(t1 / 2): l0 + l1 t + l2 t^2 = 0
  const double uc = pu + g.c;
  const double k = uc * uc + g.a * g.a + pw * pw - L * L;
  const double l0 = k - 2.0 * g.a * uc;
  const double l1 = -4.0 * g.a * pw;
  const double l2 = k + 2.0 * g.a * uc;
  const double disc = l1 * l1 - 4.0 * l0 * l2;
  if (!(disc >= 0.0)) return false;
  const double root = std::sqrt(disc);
  // the Falcon's root is (-l1 - root) / (2 l2); written without cancellation or division by l2
  double t;
  const double den = root - l1;
  if (std::abs(den) > 1e-300) {
    t = 2.0 * l0 / den;
  } else if (std::abs(l2) > 1e-300) {
    t = (-l1 - root) / (2.0 * l2);
  } else {
    return false;
  }
  const double theta1 = 2.0 * std::atan(t);
  const double theta2 = std::atan2(pw - g.a * std::sin(theta1), uc - g.a * std::cos(theta1));
  if (!std::isfinite(theta1) || !std::isfinite(theta2)) return false;
  *out = FalconArmAngles{theta1, theta2, theta3};
  return true;
}

double MaxAbs(const Eigen::Vector3d& v) { return v.cwiseAbs().maxCoeff(); }

}  // namespace

double FalconEncoderModel::RadPerCount() const {
  // the motor shaft drives the arm drum: arm angle = motor angle * shaft / drum
  return 2.0 * kPi / counts_per_rev_motor * (shaft_diameter_m / drum_diameter_m);
}

const FalconGeometry& DefaultFalconGeometry() {
  static const FalconGeometry geometry;
  return geometry;
}

const FalconEncoderModel& DefaultFalconEncoder() {
  static const FalconEncoderModel model;
  return model;
}

FalconIk FalconInverseKinematics(const Eigen::Vector3d& p_N_m, const FalconGeometry& g) {
  FalconIk ik;
  ik.reachable = p_N_m.allFinite();
  for (int i = 0; i < 3 && ik.reachable; ++i) {
    ik.reachable = SolveLeg(ToLeg(p_N_m, g.phi_rad[i], g), g, &ik.arm[i]);
  }
  return ik;
}

bool FalconJointJacobian(const FalconIk& ik, Eigen::Matrix3d* G_rad_per_m, const FalconGeometry& g) {
  if (!ik.reachable) return false;
  for (int i = 0; i < 3; ++i) {
    const FalconArmAngles& q = ik.arm[i];
    const double s3 = std::sin(q.theta3_rad), c3 = std::cos(q.theta3_rad);
    const double s2 = std::sin(q.theta2_rad), c2 = std::cos(q.theta2_rad);
    // d theta1 / d(u, v, w): the row orthogonal to d p / d theta2 and d p / d theta3
    const double den = g.a * s3 * std::sin(q.theta2_rad - q.theta1_rad);
    if (!(std::abs(den) > 1e-9)) return false;
    const double nu = c2 * s3 / den, nv = c3 / den, nw = s2 * s3 / den;
    const double cp = std::cos(g.phi_rad[i]), sp = std::sin(g.phi_rad[i]);
    (*G_rad_per_m)(i, 0) = nu * cp - nv * sp;
    (*G_rad_per_m)(i, 1) = nu * sp + nv * cp;
    (*G_rad_per_m)(i, 2) = nw;
  }
  return G_rad_per_m->allFinite();
}

bool FalconJacobian(const Eigen::Vector3d& p_N_m, Eigen::Matrix3d* J_m_per_rad, const FalconGeometry& g) {
  Eigen::Matrix3d G;
  if (!FalconJointJacobian(FalconInverseKinematics(p_N_m, g), &G, g)) return false;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(G);
  if (!lu.isInvertible()) return false;
  *J_m_per_rad = lu.inverse();
  return J_m_per_rad->allFinite();
}

FalconFk FalconForwardKinematics(const Eigen::Vector3d& theta1_rad, const Eigen::Vector3d& guess_p_N_m,
                                 const FalconFkOptions& options, const FalconGeometry& g) {
  FalconFk fk;
  fk.p_N_m = guess_p_N_m;
  if (!theta1_rad.allFinite()) {
    fk.failure = "motor angles are not finite";
    fk.residual_rad = std::numeric_limits<double>::infinity();
    return fk;
  }
  FalconIk ik = FalconInverseKinematics(guess_p_N_m, g);
  if (!ik.reachable) {
    fk.failure = "the start point is out of reach";
    fk.residual_rad = std::numeric_limits<double>::infinity();
    return fk;
  }
  Eigen::Vector3d residual = ik.Theta1() - theta1_rad;
  double error = MaxAbs(residual);
  Eigen::Vector3d p = guess_p_N_m;

  for (;;) {
    if (error <= options.tolerance_rad) {
      fk.converged = true;
      break;
    }
    if (fk.iterations >= options.max_iterations) {
      fk.failure = "no convergence within the iteration limit";
      break;
    }
    Eigen::Matrix3d G;
    if (!FalconJointJacobian(ik, &G, g)) {
      fk.failure = "singular pose on the way";
      break;
    }
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(G);
    const Eigen::Vector3d step = lu.solve(-residual);
    if (!step.allFinite()) {
      fk.failure = "singular pose on the way";
      break;
    }
    // backtracking: halve the step until the residual decreases and the point stays in reach
    double alpha = 1.0;
    bool accepted = false;
    for (int h = 0; h <= options.max_halvings; ++h, alpha *= 0.5) {
      const Eigen::Vector3d trial = p + alpha * step;
      const FalconIk trial_ik = FalconInverseKinematics(trial, g);
      if (!trial_ik.reachable) continue;
      const Eigen::Vector3d trial_residual = trial_ik.Theta1() - theta1_rad;
      const double trial_error = MaxAbs(trial_residual);
      if (trial_error < error) {
        p = trial;
        ik = trial_ik;
        residual = trial_residual;
        error = trial_error;
        accepted = true;
        break;
      }
    }
    ++fk.iterations;
    if (!accepted) {
      fk.failure = "the line search found no better point (angles out of reach?)";
      break;
    }
  }
  fk.p_N_m = p;
  fk.residual_rad = error;
  return fk;
}

Eigen::Vector3d FalconTorques(const Eigen::Matrix3d& J_m_per_rad, const Eigen::Vector3d& f_N_N) {
  return J_m_per_rad.transpose() * f_N_N;
}

FalconMotorCommands FalconMotorCommandsFromTorques(const Eigen::Vector3d& tau_Nm) {
  return FalconLimitMotorCommands(-tau_Nm * kFalconMotorCommandPerNm);
}

FalconMotorCommands FalconLimitMotorCommands(const Eigen::Vector3d& requested) {
  FalconMotorCommands out;
  out.requested = requested;
  if (!out.requested.allFinite()) {
    out.rejected = true;
    out.scale = 0.0;
    return out;
  }
  const double limit = kFalconMaxMotorCommand;
  const double largest = MaxAbs(out.requested);
  if (largest > limit) {
    out.scale = limit / largest;
    out.saturated = true;
  }
  for (int i = 0; i < 3; ++i) {
    const double v = std::clamp(std::round(out.requested[i] * out.scale), -limit, limit);
    out.command[i] = static_cast<std::int16_t>(v);
  }
  return out;
}

double FalconEncoderToTheta(std::int32_t counts, const FalconEncoderModel& m) {
  return m.zero_angle_rad + counts * m.RadPerCount();
}

std::int32_t FalconThetaToEncoder(double theta1_rad, const FalconEncoderModel& m) {
  if (!std::isfinite(theta1_rad)) return 0;
  const double counts = std::round((theta1_rad - m.zero_angle_rad) / m.RadPerCount());
  // saturate far outside int32 instead of overflowing (the caller checks the int16 range)
  return static_cast<std::int32_t>(std::clamp(counts, -2.0e9, 2.0e9));
}

Eigen::Vector3d FalconEncodersToTheta(const std::array<std::int16_t, 3>& counts, const FalconEncoderModel& m) {
  return {FalconEncoderToTheta(counts[0], m), FalconEncoderToTheta(counts[1], m), FalconEncoderToTheta(counts[2], m)};
}

}  // namespace hst::dev
