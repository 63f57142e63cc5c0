#include "core/hand_geometry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hst::core {
namespace {

HandGeometry Hand() {
  HandGeometry h;
  h.fingers[0].base_W_m = Eigen::Vector2d(-0.17, -0.08);
  h.fingers[0].elbow_sign = -1.0;
  h.fingers[1].base_W_m = Eigen::Vector2d(0.17, -0.08);
  h.fingers[1].elbow_sign = 1.0;
  return h;
}

TEST(HandGeometry, ContactFrameIsInwardAndClockwise) {
  const HandGeometry h = Hand();
  // a tip on the right of the disk: inward is -x, the rim moves clockwise (downwards) there
  const ContactFrame right = ContactFrameAt(h, Eigen::Vector2d(0.112, 0.0));
  EXPECT_NEAR((right.normal_in - Eigen::Vector2d(-1, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((right.tangent_cw - Eigen::Vector2d(0, -1)).norm(), 0.0, 1e-15);
  // on the left the clockwise rim moves upwards
  const ContactFrame left = ContactFrameAt(h, Eigen::Vector2d(-0.112, 0.0));
  EXPECT_NEAR((left.tangent_cw - Eigen::Vector2d(0, 1)).norm(), 0.0, 1e-15);
}

TEST(HandGeometry, ContactComponentsRoundTrip) {
  const HandGeometry h = Hand();
  const ContactFrame cf = ContactFrameAt(h, PolarPoint(h, 0.112, 0.4));
  const Eigen::Vector2d fw = ContactToWorld(cf, 12.0, -3.5);
  const Eigen::Vector2d back = WorldToContact(cf, fw);
  EXPECT_NEAR(back(0), 12.0, 1e-12);
  EXPECT_NEAR(back(1), -3.5, 1e-12);
  EXPECT_NEAR(fw.norm(), std::hypot(12.0, 3.5), 1e-12);
}

TEST(HandGeometry, BothTipsReachTheRimOnTheHorizontal) {
  const HandGeometry h = Hand();
  HandJoints q;
  ASSERT_TRUE(HandInverseKinematics(h, {h.contact_radius_m(), h.contact_radius_m()}, {M_PI, 0.0}, &q));
  EXPECT_NEAR((TipPosition(h, q, 0) - Eigen::Vector2d(-0.112, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((TipPosition(h, q, 1) - Eigen::Vector2d(0.112, 0)).norm(), 0.0, 1e-12);
  // elbows outwards: left finger's elbow left of its base-tip line
  EXPECT_LT(q(1), 0.0);
  EXPECT_GT(q(3), 0.0);
}

TEST(HandGeometry, RollingSatisfiesTheNoSlipRelation) {
  // R dphi_ccw = rho dtheta - r_tip dbeta along the whole arc, with phi clockwise
  const HandGeometry h = Hand();
  for (int finger = 0; finger < 2; ++finger) {
    const double theta0 = finger == 0 ? M_PI : 0.0;
    const RollingContact roll(h, finger, theta0, 0.0);
    auto beta = [&](double theta) {
      return LinkTwoAngle(*FingerInverseKinematics(h.fingers[finger], PolarPoint(h, h.contact_radius_m(), theta)));
    };
    const double phi1 = -29.0 * M_PI / 180.0;
    const double theta1 = roll.TipAngleFor(phi1);
    ASSERT_TRUE(std::isfinite(theta1));
    // integrate rho dtheta - r dbeta along the arc numerically
    double lhs = 0.0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
      const double a = theta0 + (theta1 - theta0) * i / n, b = theta0 + (theta1 - theta0) * (i + 1) / n;
      double db = beta(b) - beta(a);
      db -= 2 * M_PI * std::round(db / (2 * M_PI));
      lhs += h.contact_radius_m() * (b - a) - h.tip_radius_m * db;
    }
    EXPECT_NEAR(lhs, -h.disk_radius_m * phi1, 1e-9) << "finger " << finger;
    // a counter-clockwise disk rotation carries the tip counter-clockwise, by a different angle
    // than the disk's own (the tip also rolls on itself)
    EXPECT_GT(theta1, theta0);
    EXPECT_GT(std::abs(std::abs(theta1 - theta0) - std::abs(phi1)), 0.01);
    EXPECT_NEAR(roll.TipAngleFor(0.0), theta0, 1e-12);
  }
}

TEST(HandGeometry, RollingWithAPointTipIsPureArcLength) {
  // r_tip = 0: R dphi = rho dtheta, i.e. theta = theta0 - R/rho phi
  HandGeometry h = Hand();
  h.tip_radius_m = 0.0;
  const RollingContact roll(h, 1, 0.0, 0.0);
  EXPECT_NEAR(roll.TipAngleFor(0.3), -0.3, 1e-12);
}

}  // namespace
}  // namespace hst::core
