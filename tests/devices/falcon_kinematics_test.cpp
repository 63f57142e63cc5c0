// Falcon kinematics: IK against the leg model, the analytic Jacobian against finite differences
// of IK, IK -> FK round trips over the workspace, J^T F against virtual work, motor commands
// that never wrap, encoder conversions and the frame transform.
#include "devices/falcon_kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "devices/falcon_frames.h"

namespace hst::dev {
namespace {

// grid over the workspace box of frame D, returned in frame N
std::vector<Eigen::Vector3d> WorkspaceGrid(int n) {
  std::vector<Eigen::Vector3d> points;
  const double h = kFalconWorkspaceHalfWidth_m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d p_D(-h + 2 * h * i / (n - 1), -h + 2 * h * j / (n - 1), -h + 2 * h * k / (n - 1));
        points.push_back(FalconPositionDToN(p_D));
      }
  return points;
}

// the leg chain forward: grip centre in leg coordinates from the three joint angles
Eigen::Vector3d LegPoint(const FalconArmAngles& q, const FalconGeometry& g) {
  const double L = g.d + g.e + g.b * std::sin(q.theta3_rad);
  return {g.a * std::cos(q.theta1_rad) + L * std::cos(q.theta2_rad) - g.c, g.b * std::cos(q.theta3_rad) - g.f,
          g.a * std::sin(q.theta1_rad) + L * std::sin(q.theta2_rad)};
}

TEST(FalconKinematics, EveryPointOfTheWorkspaceBoxIsReachable) {
  for (const Eigen::Vector3d& p : WorkspaceGrid(21)) {
    EXPECT_TRUE(FalconInverseKinematics(p).reachable) << p.transpose();
  }
}

TEST(FalconKinematics, TheCentreIsWhereTheWholeBoxIsReachableAndWellConditioned) {
  // c_N = 0.120 is our choice (devices/falcon_frames.h): about it the box is reachable with a
  // well-conditioned J; about libnifalcon's getWorkspaceOrigin() z = 0.150 a fifth of it is not
  const auto box_about = [](double z_m, double* worst_condition) {
    int reachable = 0, total = 0;
    *worst_condition = 0.0;
    for (const Eigen::Vector3d& p : WorkspaceGrid(21)) {
      ++total;
      Eigen::Matrix3d J;
      if (!FalconJacobian(p + Eigen::Vector3d(0, 0, z_m - kFalconWorkspaceCentre_N_m.z()), &J)) continue;
      ++reachable;
      const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(J).singularValues();
      *worst_condition = std::max(*worst_condition, sv[0] / sv[2]);
    }
    return static_cast<double>(reachable) / total;
  };
  double condition_centre = 0.0, condition_150 = 0.0;
  const double at_centre = box_about(kFalconWorkspaceCentre_N_m.z(), &condition_centre);
  const double at_150 = box_about(0.150, &condition_150);
  std::cout << "[ figures  ] +-40 mm box about z_N = 0.120: " << 100 * at_centre << " % reachable, worst cond(J) "
            << condition_centre << "; about 0.150: " << 100 * at_150 << " %\n";
  EXPECT_EQ(at_centre, 1.0);
  EXPECT_LE(condition_centre, 10.0);
  EXPECT_LT(at_150, 0.85);
}

TEST(FalconKinematics, IkSatisfiesEveryLegChain) {
  const FalconGeometry& g = DefaultFalconGeometry();
  double worst = 0.0;
  for (const Eigen::Vector3d& p : WorkspaceGrid(11)) {
    const FalconIk ik = FalconInverseKinematics(p);
    ASSERT_TRUE(ik.reachable);
    for (int i = 0; i < 3; ++i) {
      const double cp = std::cos(g.phi_rad[i]), sp = std::sin(g.phi_rad[i]);
      const Eigen::Vector3d leg(cp * p.x() + sp * p.y() - g.r, -sp * p.x() + cp * p.y() - g.s, p.z());
      worst = std::max(worst, (LegPoint(ik.arm[i], g) - leg).norm());
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(FalconKinematics, SymmetricOnTheDeviceAxis) {
  const FalconIk ik = FalconInverseKinematics(kFalconWorkspaceCentre_N_m);
  ASSERT_TRUE(ik.reachable);
  EXPECT_NEAR(ik.arm[0].theta1_rad, ik.arm[1].theta1_rad, 1e-12);
  EXPECT_NEAR(ik.arm[0].theta1_rad, ik.arm[2].theta1_rad, 1e-12);
  // the legs straighten as the grip comes toward the user: theta1 grows with z
  const FalconIk out = FalconInverseKinematics(kFalconWorkspaceCentre_N_m + Eigen::Vector3d(0, 0, 0.02));
  EXPECT_GT(out.arm[0].theta1_rad, ik.arm[0].theta1_rad);
}

TEST(FalconKinematics, OutOfReachIsReportedNotNaN) {
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0.3, 0, 0.12),
                                   Eigen::Vector3d(0, 0, std::nan(""))}) {
    const FalconIk ik = FalconInverseKinematics(p);
    EXPECT_FALSE(ik.reachable) << p.transpose();
    Eigen::Matrix3d J;
    EXPECT_FALSE(FalconJacobian(p, &J));
  }
}

TEST(FalconKinematics, JacobianMatchesFiniteDifferencesOfIk) {
  const double h = 1e-6;
  double worst_relative = 0.0;
  for (const Eigen::Vector3d& p : WorkspaceGrid(11)) {
    Eigen::Matrix3d G;
    ASSERT_TRUE(FalconJointJacobian(FalconInverseKinematics(p), &G));
    Eigen::Matrix3d fd;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d dp = Eigen::Vector3d::Zero();
      dp[j] = h;
      fd.col(j) = (FalconInverseKinematics(p + dp).Theta1() - FalconInverseKinematics(p - dp).Theta1()) / (2 * h);
    }
    worst_relative = std::max(worst_relative, (G - fd).cwiseAbs().maxCoeff() / G.cwiseAbs().maxCoeff());
  }
  std::cout << "[ figures  ] Jacobian vs finite differences of IK: worst relative error " << worst_relative << "\n";
  RecordProperty("jacobian_worst_relative_error", std::to_string(worst_relative));
  EXPECT_LE(worst_relative, 1e-6);
}

TEST(FalconKinematics, IkThenFkRoundTripsOverTheWorkspace) {
  double worst_m = 0.0, worst_quantised_m = 0.0;
  int worst_iterations = 0;
  for (const Eigen::Vector3d& p : WorkspaceGrid(21)) {
    const FalconIk ik = FalconInverseKinematics(p);
    ASSERT_TRUE(ik.reachable);
    // cold start from the workspace centre, as after homing
    const FalconFk fk = FalconForwardKinematics(ik.Theta1(), kFalconWorkspaceCentre_N_m);
    ASSERT_TRUE(fk.converged) << p.transpose() << " " << fk.failure;
    ASSERT_TRUE(fk.p_N_m.allFinite());
    worst_m = std::max(worst_m, (fk.p_N_m - p).norm());
    worst_iterations = std::max(worst_iterations, fk.iterations);

    // through the encoders: what the device can resolve
    std::array<std::int16_t, 3> counts;
    for (int i = 0; i < 3; ++i) counts[i] = static_cast<std::int16_t>(FalconThetaToEncoder(ik.arm[i].theta1_rad));
    const FalconFk fq = FalconForwardKinematics(FalconEncodersToTheta(counts), p);
    ASSERT_TRUE(fq.converged);
    worst_quantised_m = std::max(worst_quantised_m, (fq.p_N_m - p).norm());
  }
  std::cout << "[ figures  ] IK->FK over 21^3 workspace grid: worst error " << worst_m * 1e3
            << " mm, worst Newton iterations " << worst_iterations << "; through encoder counts: worst "
            << worst_quantised_m * 1e3 << " mm\n";
  RecordProperty("ik_fk_worst_error_mm", std::to_string(worst_m * 1e3));
  RecordProperty("ik_fk_quantised_worst_error_mm", std::to_string(worst_quantised_m * 1e3));
  EXPECT_LE(worst_m, 1e-4);  // the target is 0.1 mm; exact angles do far better
  EXPECT_LE(worst_m, 1e-9);
  EXPECT_LE(worst_iterations, 10);
  EXPECT_LE(worst_quantised_m, 1e-4);
}

TEST(FalconKinematics, FkReportsFailureForImpossibleAngles) {
  const FalconFk fk = FalconForwardKinematics(Eigen::Vector3d(2.0, 2.0, 2.0), kFalconWorkspaceCentre_N_m);  // past full reach
  EXPECT_FALSE(fk.converged);
  EXPECT_TRUE(fk.p_N_m.allFinite());
  EXPECT_GT(fk.residual_rad, 1e-3);
  EXPECT_STRNE(fk.failure, "");

  const FalconFk nan = FalconForwardKinematics(Eigen::Vector3d(std::nan(""), 0, 0), kFalconWorkspaceCentre_N_m);
  EXPECT_FALSE(nan.converged);
  EXPECT_EQ(nan.iterations, 0);

  const FalconFk bad_start = FalconForwardKinematics(Eigen::Vector3d(0.8, 0.8, 0.8), Eigen::Vector3d(0, 0, 1.0));
  EXPECT_FALSE(bad_start.converged);
}

TEST(FalconKinematics, TorquesObeyVirtualWork) {
  // tau . d theta = F . dp for a small joint motion, dp computed by FK (independent of J)
  std::mt19937 rng(17);
  std::normal_distribution<double> normal(0.0, 1.0);
  double worst = 0.0;
  for (const Eigen::Vector3d& p : WorkspaceGrid(5)) {
    Eigen::Matrix3d J;
    ASSERT_TRUE(FalconJacobian(p, &J));
    const Eigen::Vector3d theta = FalconInverseKinematics(p).Theta1();
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::Vector3d F(normal(rng), normal(rng), normal(rng));
      const Eigen::Vector3d dtheta = 1e-6 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      const FalconFk plus = FalconForwardKinematics(theta + dtheta, p);
      const FalconFk minus = FalconForwardKinematics(theta - dtheta, p);
      ASSERT_TRUE(plus.converged && minus.converged);
      const double work_force = F.dot(plus.p_N_m - minus.p_N_m) / 2;
      const double work_torque = FalconTorques(J, F).dot(dtheta);
      worst = std::max(worst, std::abs(work_force - work_torque) / (F.norm() * (J * dtheta).norm()));
    }
  }
  EXPECT_LE(worst, 1e-5);
}

TEST(FalconKinematics, JacobianIsNotSymmetricSoTheTransposeMatters) {
  // libnifalcon's in-place transpose leaves a symmetric matrix; the true J is not symmetric, so
  // J^T F and J F differ and only J^T F passes the virtual-work test above
  Eigen::Matrix3d J;
  ASSERT_TRUE(FalconJacobian(kFalconWorkspaceCentre_N_m + Eigen::Vector3d(0.02, -0.01, 0.01), &J));
  EXPECT_GT((J - J.transpose()).norm(), 1e-3 * J.norm());
}

TEST(FalconKinematics, PullTowardTheUserGivesEqualNegativeCommands) {
  Eigen::Matrix3d J;
  ASSERT_TRUE(FalconJacobian(kFalconWorkspaceCentre_N_m, &J));
  const FalconMotorCommands m = FalconMotorCommandsFromTorques(FalconTorques(J, Eigen::Vector3d(0, 0, 1.0)));
  EXPECT_LT(m.command[0], 0);
  EXPECT_NEAR(m.command[0], m.command[1], 1);
  EXPECT_NEAR(m.command[0], m.command[2], 1);
  EXPECT_FALSE(m.saturated);
}

TEST(FalconKinematics, MotorCommandsNeverWrapAndKeepDirection) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> log_magnitude(-2.0, 12.0);
  const std::vector<Eigen::Vector3d> grid = WorkspaceGrid(7);
  int beyond_int16 = 0, naive_wraps = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Eigen::Vector3d& p = grid[static_cast<std::size_t>(trial) % grid.size()];
    Eigen::Matrix3d J;
    ASSERT_TRUE(FalconJacobian(p, &J));
    const Eigen::Vector3d F = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized() *
                              std::pow(10.0, log_magnitude(rng));
    const FalconMotorCommands m = FalconMotorCommandsFromTorques(FalconTorques(J, F));
    ASSERT_FALSE(m.rejected);
    const double largest = m.requested.cwiseAbs().maxCoeff();
    if (largest > 32767) ++beyond_int16;
    for (int i = 0; i < 3; ++i) {
      // what a packer without the clamp would send: the low 16 bits
      const auto naive = static_cast<std::int16_t>(static_cast<std::int64_t>(m.requested[i]) & 0xffff);
      if (naive != 0 && (naive > 0) != (m.requested[i] > 0)) ++naive_wraps;
      // ours: never the opposite sign, within range, proportional to the request
      EXPECT_LE(std::abs(static_cast<int>(m.command[i])), 32767);
      if (std::abs(m.requested[i] * m.scale) >= 0.5) {
        EXPECT_EQ(m.command[i] > 0, m.requested[i] > 0) << "trial " << trial;
      }
      EXPECT_NEAR(m.command[i], m.requested[i] * m.scale, 0.5 + 1e-9);
    }
    EXPECT_EQ(m.saturated, largest > 32767);
    if (m.saturated) {
      int biggest = 0;
      for (std::int16_t c : m.command) biggest = std::max(biggest, std::abs(static_cast<int>(c)));
      EXPECT_EQ(biggest, 32767);
    }
  }
  // the property was exercised where it matters
  EXPECT_GT(beyond_int16, 1000);
  EXPECT_GT(naive_wraps, 100);
}

TEST(FalconKinematics, NonFiniteTorquesSendZero) {
  for (double bad : {std::nan(""), double(INFINITY), -double(INFINITY)}) {
    const FalconMotorCommands m = FalconMotorCommandsFromTorques(Eigen::Vector3d(0.1, bad, 0.0));
    EXPECT_TRUE(m.rejected);
    EXPECT_EQ(m.command, (std::array<std::int16_t, 3>{0, 0, 0}));
  }
}

TEST(FalconKinematics, EncoderConversionRoundTripsAndHasTheDocumentedResolution) {
  const double deg_per_count = DefaultFalconEncoder().RadPerCount() * 180.0 / 3.14159265358979323846;
  EXPECT_NEAR(deg_per_count, 0.0364, 1e-4);
  EXPECT_NEAR(FalconEncoderToTheta(0), 35.0 * 3.14159265358979323846 / 180.0, 1e-12);
  for (int c = -32768; c <= 32767; c += 7) EXPECT_EQ(FalconThetaToEncoder(FalconEncoderToTheta(c)), c);
  EXPECT_EQ(FalconThetaToEncoder(std::nan("")), 0);
}

TEST(FalconFrames, TransformIsARotationAboutTheCentre) {
  Eigen::Matrix3d R;
  for (int j = 0; j < 3; ++j) R.col(j) = FalconVectorNToD(Eigen::Vector3d::Unit(j));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
  EXPECT_TRUE((R * R.transpose()).isIdentity(1e-15));
  EXPECT_TRUE(FalconPositionNToD(kFalconWorkspaceCentre_N_m).isZero(1e-15));
  // toward the user (+x_D) is out of the device front (+z_N); right is +x_N; up is +y_N
  EXPECT_TRUE(FalconVectorDToN(Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(FalconVectorDToN(Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(FalconVectorDToN(Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY()));
  const Eigen::Vector3d p_D(0.01, -0.02, 0.03);
  EXPECT_TRUE(FalconPositionNToD(FalconPositionDToN(p_D)).isApprox(p_D, 1e-15));
}

}  // namespace
}  // namespace hst::dev
