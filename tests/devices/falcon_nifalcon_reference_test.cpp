// The Falcon kinematics against libnifalcon's: IK angles, encoder counts, FK of those counts and
// the Jacobian at ten points, with numbers computed by libnifalcon's own code (not by ours), plus
// the workspace centre worked out by hand from libnifalcon's published constants.
//
// Where the table comes from: libnifalcon commit f7c727aa24403ea10dc1507d7d396eeb7d55564a
// (2019-05-10): include/falcon/core/FalconGeometry.h (a 0.060, b 0.1025, c 0.01443, d = e 0.01125,
// f -0.025, r 0.0400, s -0.02309, phi 90, -30, -150 deg + 15 deg, PI = 3.14159265),
// include/falcon/core/FalconKinematic.h (getTheta) and src/kinematic/FalconKinematicStamper.cpp
// (IK, jacobian, getPosition), compiled in a scratch folder outside this repository (nothing of
// it is committed) with its Angle struct widened from float to double for more digits (the float
// build agrees to 7e-8 rad and gives the same counts). Per point, in frame N (metres):
//   theta    FalconKinematicStamper::IK: theta1, theta2, theta3 of each arm (rad)
//   counts   the count whose getTheta() is nearest theta1: round((theta1 / 0.0174532925 - 35) /
//            0.036434659091), 0.036434659091 deg per count = (0.01425 pi / 1280) / (0.110 pi / 360)
//   G        d theta1 / d p (rad/m): central differences (h = 1 um) of libnifalcon's IK
//   lib_G_w  the z column of the matrix libnifalcon's jacobian() inverts: sin^2(theta2) / den
//            where the derivative of its IK has sin(theta2) sin(theta3) / den (the x and y
//            columns are the same as G's)
//   fk       the point where libnifalcon's IK gives exactly getTheta(counts) (Newton on its IK to
//            1e-14 rad): forward kinematics of the counts
//   fk_lib   what libnifalcon's getPosition(counts) returns on a fresh object: it starts at
//            (0, 0, 0.08) and stops once the angle error is below 0.01 rad: 0.1 to 0.3 mm from fk
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>

#include "devices/falcon_frames.h"
#include "devices/falcon_kinematics.h"

namespace hst::dev {
namespace {

using Row3 = std::array<double, 3>;
constexpr double kPi = 3.14159265358979323846;

struct NifalconPoint {
  Row3 p_N_m;
  std::array<Row3, 3> theta;  // per arm: theta1, theta2, theta3
  std::array<int, 3> counts;
  std::array<Row3, 3> G;      // rows: arms; columns: x, y, z
  Row3 lib_G_w;
  Row3 fk_N_m;
  Row3 fk_lib_N_m;
};

// clang-format off
const NifalconPoint kNifalcon[] = {
    {{0.000, 0.000, 0.120},
     {{{0.4174482307, 2.2697699334, 1.5894315517}, {0.4174482307, 2.2697699334, 1.5894315517}, {0.4174482307, 2.2697699334, 1.5894315517}}},
     {-304, -304, -304},
     {{{3.20162000, -10.69927036, 13.28122857}, {-10.86664993, 2.57695089, 13.28122857}, {7.66502986, 8.12231945, 13.28122857}}},
     {10.16858594, 10.16858594, 10.16858594},
     {0.000000000000, 0.000000000000, 0.120007676989},
     {0.000000000, 0.000000000, 0.119904765}},
    {{0.020, 0.000, 0.120},
     {{{0.5142681648, 2.3129833746, 1.7794137298}, {0.2211736124, 2.1159334429, 1.5389238000}, {0.5956728709, 2.3735069715, 1.4511733278}}},
     {-152, -613, -24},
     {{{6.49154952, -10.23261588, 12.60929386}, {-8.66076728, 2.90096734, 15.03293205}, {10.10876315, 7.21387284, 11.83201048}}},
     {9.49890325, 12.86053342, 8.27957184},
     {0.020001728571, -0.000001163614, 0.119993371518},
     {0.019811142, -0.000008538, 0.119960312}},
    {{-0.040, 0.000, 0.120},
     {{{0.4241279503, 2.2036015590, 1.2043365586}, {0.9127500375, 2.5183552502, 1.6907202733}, {0.2227445998, 2.0524938483, 1.8698104894}}},
     {-294, 475, -610},
     {{{-3.70794827, -11.42436002, 13.73755270}, {-13.60012874, 1.56366597, 9.73367909}, {1.89003646, 9.40631262, 15.27960571}}},
     {11.86541639, 5.72232617, 14.16968199},
     {-0.040009054401, 0.000023354350, 0.120001054561},
     {-0.039733525, -0.000005069, 0.120015414}},
    {{0.000, 0.020, 0.120},
     {{{0.2245685821, 2.1164505742, 1.6399869431}, {0.5017064949, 2.3115672559, 1.4001298451}, {0.6047294215, 2.3743902390, 1.7280498384}}},
     {-607, -172, -10},
     {{{3.53501451, -8.48984133, 15.01376909}, {-10.41720114, 5.85203941, 12.65916779}, {6.74788802, 10.56038487, 11.80132091}}},
     {12.86436944, 9.47953592, 8.29391889},
     {0.000007557498, 0.019971508998, 0.120002252440},
     {-0.000006230, 0.019780423, 0.119969208}},
    {{0.000, -0.040, 0.120},
     {{{0.9062806647, 2.5182368123, 1.4883344954}, {0.4505550309, 2.2062417840, 1.9774964857}, {0.2037899320, 2.0500123466, 1.3105589299}}},
     {465, -252, -640},
     {{{2.17364677, -13.43887495, 9.73763276}, {-11.61103915, -4.44948460, 13.64603389}, {8.90775117, 2.38575352, 15.36852681}}},
     {5.70385297, 11.95781362, 14.11254964},
     {0.000006646709, -0.040016212087, 0.120004925787},
     {-0.000025726, -0.039742328, 0.120019175}},
    {{0.000, 0.000, 0.160},
     {{{0.9797653676, 2.0624582009, 1.5894315517}, {0.9797653676, 2.0624582009, 1.5894315517}, {0.9797653676, 2.0624582009, 1.5894315517}}},
     {580, 580, 580},
     {{{2.64539620, -8.51391830, 16.63507225}, {-8.69596764, 1.96597881, 16.63507225}, {6.05057140, 6.54793949, 16.63507225}}},
     {14.66718662, 14.66718662, 14.66718662},
     {0.000000000000, 0.000000000000, 0.159995469157},
     {0.000000000, 0.000000000, 0.159849565}},
    {{0.000, 0.000, 0.100},
     {{{0.1397672949, 2.3185263182, 1.5894315517}, {0.1397672949, 2.3185263182, 1.5894315517}, {0.1397672949, 2.3185263182, 1.5894315517}}},
     {-741, -741, -741},
     {{{3.93904141, -13.23854924, 14.88836743}, {-13.43444067, 3.20796466, 14.88836743}, {9.49539920, 10.03058460, 14.88836743}}},
     {10.91855759, 10.91855759, 10.91855759},
     {0.000000000000, 0.000000000000, 0.099992780784},
     {0.000000000, 0.000000000, 0.099887373}},
    {{0.000, 0.000, 0.150},
     {{{0.8245506683, 2.1299881217, 1.5894315517}, {0.8245506683, 2.1299881217, 1.5894315517}, {0.8245506683, 2.1299881217, 1.5894315517}}},
     {336, 336, 336},
     {{{2.68232141, -8.76687365, 14.64050961}, {-8.93349600, 2.06047832, 14.64050961}, {6.25117455, 6.70639534, 14.64050961}}},
     {12.41268304, 12.41268304, 12.41268304},
     {0.000000000000, 0.000000000000, 0.149998536194},
     {0.000000000, 0.000000000, 0.149882117}},
    {{0.020, -0.015, 0.135},
     {{{0.8517239437, 2.3270037394, 1.7408462180}, {0.4208830999, 2.0480344200, 1.6805041329}, {0.6945236225, 2.2323206935, 1.3460932126}}},
     {379, -299, 132},
     {{{5.75038802, -10.35295045, 12.17957717}, {-7.88226909, 0.20842977, 14.82798858}, {9.93888629, 4.54867127, 13.15810860}}},
     {8.98961863, 13.25087439, 10.65023750},
     {0.020024145195, -0.014998099540, 0.135002461528},
     {0.019848105, -0.014836040, 0.134937724}},
    {{-0.030, 0.025, 0.095},
     {{{-0.2820121735, 2.0012428812, 1.3684694798}, {0.6432553749, 2.6454858567, 1.4291172124}, {0.1878590813, 2.3391072961, 1.9801944884}}},
     {-1404, 51, -665},
     {{{-1.98533014, -10.04617638, 20.01478281}, {-14.90879749, 6.70417465, 8.73371902}, {3.67845976, 15.90916121, 14.33214960}}},
     {18.56777635, 4.19937310, 11.23444868},
     {-0.029998340408, 0.025003158134, 0.095005103616},
     {-0.029782566, 0.024867059, 0.095032424}},
};
// clang-format on

Eigen::Vector3d V(const Row3& r) { return {r[0], r[1], r[2]}; }

Eigen::Matrix3d M(const std::array<Row3, 3>& rows) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  return m;
}

std::array<std::int16_t, 3> Counts(const NifalconPoint& q) {
  return {static_cast<std::int16_t>(q.counts[0]), static_cast<std::int16_t>(q.counts[1]),
          static_cast<std::int16_t>(q.counts[2])};
}

// the pre-2009 FalconGeometry.h values this project used until the fix
FalconGeometry OldGeometry() {
  FalconGeometry g;
  g.c = 0.014;
  g.r = 0.037233758;
  g.s = -0.027330909;
  return g;
}

TEST(FalconNifalcon, CentreMatchesTheClosedForm) {
  // On the device axis p = (0, 0, z) every leg sees u = -r, v = -s, w = z, so with libnifalcon's
  // constants typed in here (not read from our FalconGeometry):
  //   cos theta3 = (v + f) / b = (0.02309 - 0.025) / 0.1025          theta3 = 1.5894316 rad
  //   L = d + e + b sin theta3 = 0.1249822 m;  A = u + c = -0.02557 m
  //   (A - a cos t1)^2 + (z - a sin t1)^2 = L^2  <=>  A cos t1 + z sin t1 = (A^2 + z^2 + a^2 - L^2) / 2a
  //   theta1 = atan2(z, A) - acos((A^2 + z^2 + a^2 - L^2) / (2 a sqrt(A^2 + z^2)))   (elbow out)
  //          = 1.7807398 - 1.3632916 = 0.4174482 rad = 23.918 deg at z = 0.12
  //   theta2 = acos((A - a cos theta1) / L) (libnifalcon's form) = 2.2697699 rad
  //   count  = round((23.918 - 35) / 0.0364347) = round(-304.2) = -304
  // and d theta1 / dz, from differentiating the circle condition at fixed u, v:
  //   (z / a - sin theta1) / (z cos theta1 - A sin theta1) = 13.281 rad/m, the same for each leg.
  const double a = 0.060, b = 0.1025, c = 0.01443, d = 0.01125, e = 0.01125, f = -0.025, r = 0.0400, s = -0.02309;
  const double z = 0.12;
  const double theta3 = std::acos((-s + f) / b);
  const double L = d + e + b * std::sin(theta3);
  const double A = -r + c;
  const double theta1 = std::atan2(z, A) - std::acos((A * A + z * z + a * a - L * L) / (2 * a * std::hypot(A, z)));
  const double theta2 = std::acos((A - a * std::cos(theta1)) / L);
  const double dtheta1_dz = (z / a - std::sin(theta1)) / (z * std::cos(theta1) - A * std::sin(theta1));
  EXPECT_NEAR(theta1, 0.4174482, 1e-7);
  EXPECT_NEAR(dtheta1_dz, 13.281, 1e-3);

  const Eigen::Vector3d centre(0, 0, z);
  EXPECT_TRUE(kFalconWorkspaceCentre_N_m.isApprox(centre));
  const FalconIk ik = FalconInverseKinematics(centre);
  ASSERT_TRUE(ik.reachable);
  Eigen::Matrix3d G;
  ASSERT_TRUE(FalconJointJacobian(ik, &G));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ik.arm[i].theta1_rad, theta1, 1e-12);
    EXPECT_NEAR(ik.arm[i].theta2_rad, theta2, 1e-12);
    EXPECT_NEAR(ik.arm[i].theta3_rad, theta3, 1e-12);
    EXPECT_EQ(FalconThetaToEncoder(ik.arm[i].theta1_rad), -304);
    EXPECT_NEAR(G(i, 2), dtheta1_dz, 1e-9);
  }
  // the table's first row is the same point, from libnifalcon's code
  EXPECT_NEAR(kNifalcon[0].theta[0][0], theta1, 1e-8);
  EXPECT_EQ(kNifalcon[0].counts[0], -304);
  EXPECT_NEAR(kNifalcon[0].G[0][2], dtheta1_dz, 1e-6);
}

TEST(FalconNifalcon, EncoderAnglesAreLibnifalconsGetTheta) {
  // getTheta(count) = (0.01425 pi / (320 * 4) * count) / (pi 0.110 / 360) + 35 degrees
  for (int count = -32768; count <= 32767; count += 97) {
    const double deg = (0.01425 * kPi / (320 * 4) * count) / (kPi * 0.110 / 360.0) + 35.0;
    EXPECT_NEAR(FalconEncoderToTheta(count), deg * kPi / 180.0, 1e-12) << count;
  }
}

TEST(FalconNifalcon, IkAnglesAndCountsMatchLibnifalcon) {
  double worst = 0.0;
  for (const NifalconPoint& q : kNifalcon) {
    const FalconIk ik = FalconInverseKinematics(V(q.p_N_m));
    ASSERT_TRUE(ik.reachable) << V(q.p_N_m).transpose();
    for (std::size_t i = 0; i < 3; ++i) {
      const FalconArmAngles& arm = ik.arm[i];
      worst = std::max({worst, std::abs(arm.theta1_rad - q.theta[i][0]), std::abs(arm.theta2_rad - q.theta[i][1]),
                        std::abs(arm.theta3_rad - q.theta[i][2])});
      EXPECT_EQ(FalconThetaToEncoder(arm.theta1_rad), q.counts[i]) << V(q.p_N_m).transpose() << " arm " << i;
    }
  }
  std::cout << "[ figures  ] IK vs libnifalcon at " << std::size(kNifalcon) << " points: worst " << worst
            << " rad\n";
  RecordProperty("ik_vs_libnifalcon_worst_rad", std::to_string(worst));
  EXPECT_LE(worst, 1e-8);  // the table has 10 decimals; libnifalcon's PI = 3.14159265 costs 4e-9
}

TEST(FalconNifalcon, FkOfTheCountsMatchesLibnifalcon) {
  double worst = 0.0, worst_lib = 0.0;
  for (const NifalconPoint& q : kNifalcon) {
    // cold start at the workspace centre, as after homing
    const FalconFk fk = FalconForwardKinematics(FalconEncodersToTheta(Counts(q)), kFalconWorkspaceCentre_N_m);
    ASSERT_TRUE(fk.converged) << fk.failure;
    worst = std::max(worst, (fk.p_N_m - V(q.fk_N_m)).norm());
    worst_lib = std::max(worst_lib, (fk.p_N_m - V(q.fk_lib_N_m)).norm());
  }
  std::cout << "[ figures  ] FK of libnifalcon's counts: worst " << worst * 1e3 << " mm from the exact solution of its IK, "
            << worst_lib * 1e3 << " mm from its getPosition (which stops at 0.01 rad)\n";
  RecordProperty("fk_vs_libnifalcon_worst_mm", std::to_string(worst * 1e3));
  RecordProperty("fk_vs_libnifalcon_getposition_worst_mm", std::to_string(worst_lib * 1e3));
  EXPECT_LE(worst, 1e-8);
  EXPECT_LE(worst_lib, 0.5e-3);
}

TEST(FalconNifalcon, JacobianIsTheDerivativeOfLibnifalconsIk) {
  double worst = 0.0, worst_J = 0.0;
  for (const NifalconPoint& q : kNifalcon) {
    const Eigen::Vector3d p = V(q.p_N_m);
    const FalconIk ik = FalconInverseKinematics(p);
    Eigen::Matrix3d G, J;
    ASSERT_TRUE(FalconJointJacobian(ik, &G));
    ASSERT_TRUE(FalconJacobian(p, &J));
    const Eigen::Matrix3d G_ref = M(q.G);
    const Eigen::Matrix3d J_ref = G_ref.inverse();  // d p / d theta1 from libnifalcon's numbers
    worst = std::max(worst, (G - G_ref).cwiseAbs().maxCoeff() / G_ref.cwiseAbs().maxCoeff());
    worst_J = std::max(worst_J, (J - J_ref).cwiseAbs().maxCoeff() / J_ref.cwiseAbs().maxCoeff());
    // libnifalcon's jacobian(): the same x and y columns, sin theta2 in place of sin theta3 in z
    for (int i = 0; i < 3; ++i) {
      const FalconArmAngles& arm = ik.arm[i];
      const double lib_w = G(i, 2) * std::sin(arm.theta2_rad) / std::sin(arm.theta3_rad);
      EXPECT_NEAR(lib_w, q.lib_G_w[i], 1e-6 * std::abs(q.lib_G_w[i]));
      EXPECT_GT(std::abs(q.lib_G_w[i] - G_ref(i, 2)), 0.05 * std::abs(G_ref(i, 2)));  // not its IK's derivative
    }
  }
  std::cout << "[ figures  ] Jacobian vs libnifalcon's IK derivative: worst relative " << worst << " (G), "
            << worst_J << " (J = G^-1)\n";
  EXPECT_LE(worst, 1e-6);
  EXPECT_LE(worst_J, 1e-6);
}

TEST(FalconNifalcon, ThePre2009ConstantsAreMillimetresOff) {
  // the check above would catch the constants this project had before (the test can fail)
  const FalconGeometry old = OldGeometry();
  const FalconIk ik = FalconInverseKinematics(kFalconWorkspaceCentre_N_m, old);
  ASSERT_TRUE(ik.reachable);
  EXPECT_EQ(FalconThetaToEncoder(ik.arm[0].theta1_rad), -345);
  double least = 1.0, most = 0.0;
  for (const NifalconPoint& q : kNifalcon) {
    const FalconFk fk =
        FalconForwardKinematics(FalconEncodersToTheta(Counts(q)), kFalconWorkspaceCentre_N_m, {}, old);
    ASSERT_TRUE(fk.converged) << fk.failure;
    const double error = (fk.p_N_m - V(q.fk_N_m)).norm();
    least = std::min(least, error);
    most = std::max(most, error);
  }
  std::cout << "[ figures  ] the old constants' FK of libnifalcon's counts: " << least * 1e3 << " to " << most * 1e3
            << " mm off\n";
  EXPECT_GT(least, 1e-3);
}

}  // namespace
}  // namespace hst::dev
