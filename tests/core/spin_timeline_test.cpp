#include "core/spin_timeline.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/scripted_expert.h"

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

TEST(SpinTimeline, ReadsThePhasesOffTheExpertsOwnSignals) {
  const SpinParams p;
  ExpertStyle style = NominalExpertStyle(p);
  style.spin_shift_s = 0.04;  // a late spin, so nothing is taken from the nominal timeline
  const ReferenceProfile plan = PlanExpertMotion(Hand(), p, style);
  Eigen::VectorXd t(plan.samples());
  for (int i = 0; i < plan.samples(); ++i) t(i) = plan.t0_s + plan.dt_s * i;
  const SpinTimeline est = EstimateSpinTimeline(t, plan.q_rad, plan.f_N);
  const SpinTimeline& truth = plan.timeline;
  EXPECT_NEAR(est.grasp_start_s, truth.grasp_start_s, 0.03);
  EXPECT_NEAR(est.squeeze_end_s, truth.squeeze_end_s, 0.03);
  EXPECT_NEAR(est.windup_start_s, truth.windup_start_s, 0.06);
  EXPECT_NEAR(est.spin_start_s, truth.spin_start_s, 0.06);
  EXPECT_NEAR(est.release_start_s, truth.release_start_s, 0.002);
  // back at rest: never before the planned end of the return, and not much after it
  EXPECT_GE(est.return_end_s, truth.return_end_s - 0.03);
  EXPECT_LE(est.return_end_s, truth.return_end_s + 0.08);
  EXPECT_NEAR(est.end_s, t(t.size() - 1), 1e-12);
}

TEST(SpinTimeline, SignalsWithoutASpinAreRejected) {
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(100, 0.0, 0.099);
  EXPECT_THROW(EstimateSpinTimeline(t, Eigen::MatrixXd::Zero(100, 4), Eigen::MatrixXd::Zero(100, 4)), InputError);
  EXPECT_THROW(EstimateSpinTimeline(t, Eigen::MatrixXd::Zero(50, 4), Eigen::MatrixXd::Zero(100, 4)), InputError);
}

}  // namespace
}  // namespace hst::core
