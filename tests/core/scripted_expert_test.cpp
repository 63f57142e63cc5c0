#include "core/scripted_expert.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hst::core {
namespace {

constexpr double kDeg = M_PI / 180.0;

HandGeometry Hand() {
  HandGeometry h;
  h.fingers[0].base_W_m = Eigen::Vector2d(-0.17, -0.08);
  h.fingers[0].elbow_sign = -1.0;
  h.fingers[1].base_W_m = Eigen::Vector2d(0.17, -0.08);
  h.fingers[1].elbow_sign = 1.0;
  return h;
}

TEST(ScriptedExpert, PlansTheThesisMotion) {
  const HandGeometry h = Hand();
  const SpinParams p;
  const ReferenceProfile plan = PlanExpertMotion(h, p, NominalExpertStyle(p));
  EXPECT_EQ(plan.samples(), 3000);
  // starts open, ends in the catch-ready pose, at rest
  EXPECT_NEAR((plan.At(0.0).q_rad - OpenPose(h, p)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((plan.At(2.9).q_rad - CatchReadyPose(h, p)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(plan.At(2.9).qdot_rad_per_s.norm(), 0.0, 1e-9);
  // squeeze only while manipulating
  EXPECT_DOUBLE_EQ(plan.At(0.3).f_N(0), 0.0);
  EXPECT_NEAR(plan.At(1.2).f_N(0), p.expert.squeeze_N, 1e-12);
  EXPECT_DOUBLE_EQ(plan.At(2.2).f_N(2), 0.0);
  // the tips stay on the rim while rolling, and sit where the no-slip relation puts them at the
  // end of the wind-up
  const double rho = h.contact_radius_m() - p.expert.grasp_depth_m;
  for (double t : {0.7, 1.2, 1.7, 1.9, 2.0}) {
    for (int f = 0; f < 2; ++f)
      EXPECT_NEAR((TipPosition(h, plan.At(t).q_rad, f) - h.disk_center_W_m).norm(), rho, 1e-6) << t;
  }
  const double theta_wound = PolarAngle(h, TipPosition(h, plan.At(1.65).q_rad, 1));
  EXPECT_NEAR(theta_wound, RollingContact(h, 1, 0.0, 0.0).TipAngleFor(-29 * kDeg), 1e-9);
  // the impulsive feed-forward peaks at I * 1.875 omega / D / (2R) ~ 6.5 N per finger
  double peak = 0.0;
  for (int k = 0; k < plan.samples(); ++k) peak = std::max(peak, plan.f_N(k, 1));
  const double omega = p.expert.spin_speed_deg_per_s * kDeg, d = 0.30;
  EXPECT_NEAR(peak, h.disk_inertia_kg_m2 * 1.875 * omega / d / (2 * h.disk_radius_m), 0.01);
  EXPECT_NEAR(peak, 6.6, 0.2);
}

TEST(ScriptedExpert, DemonstrationsVaryWithTheSeedAndRepeatWithIt) {
  const SpinParams p;
  SpinRandom a(7), b(7), c(8);
  const ExpertStyle sa = DrawExpertStyle(p, a), sb = DrawExpertStyle(p, b), sc = DrawExpertStyle(p, c);
  EXPECT_EQ(sa.windup_deg, sb.windup_deg);
  EXPECT_EQ(sa.spin_shift_s, sb.spin_shift_s);
  EXPECT_NE(sa.windup_deg, sc.windup_deg);
  // perturbed timelines stay ordered
  for (std::uint64_t seed = 1; seed < 50; ++seed) {
    SpinRandom r(seed);
    const SpinTimeline t = ExpertTimeline(p, DrawExpertStyle(p, r));
    EXPECT_LT(t.windup_start_s, t.windup_end_s);
    EXPECT_LT(t.windup_end_s, t.spin_start_s);
    EXPECT_LT(t.spin_start_s, t.release_start_s);
    EXPECT_LT(t.return_end_s, t.end_s);
  }
}

}  // namespace
}  // namespace hst::core
