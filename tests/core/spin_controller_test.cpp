#include "core/spin_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/scripted_expert.h"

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

HandSensors At(double t, const HandJoints& q) {
  HandSensors s;
  s.t_s = t;
  s.q_rad = q;
  return s;
}

TEST(ControlTorques, IsJacobianTransposeForcePlusJointPd) {
  const HandGeometry h = Hand();
  const ControlGains g;
  HandJoints q;
  ASSERT_TRUE(HandInverseKinematics(h, {0.112, 0.112}, {M_PI, 0.0}, &q));
  HandReference ref;
  ref.q_rad = q;
  ref.q_rad(0) += 0.01;                    // a joint error on finger 1
  ref.qdot_rad_per_s(3) = 0.4;             // a rate error on finger 2
  ref.f_N << 12.0, 2.0, 12.0, 2.0;         // squeeze and a clockwise push
  const HandJoints tau = ControlTorques(h, g, At(0.0, q), ref);
  for (int f = 0; f < 2; ++f) {
    const Eigen::Vector2d qf = q.segment<2>(2 * f);
    const ContactFrame cf = ContactFrameAt(h, FingertipPosition(h.fingers[f], qf));
    const Eigen::Vector2d F = 12.0 * cf.normal_in + 2.0 * cf.tangent_cw;
    Eigen::Vector2d expected = FingerJacobian(h.fingers[f], qf).transpose() * F;
    expected += g.kp_Nm_per_rad * (ref.q_rad.segment<2>(2 * f) - qf) + g.kd_Nm_s_per_rad * ref.qdot_rad_per_s.segment<2>(2 * f);
    EXPECT_NEAR((tau.segment<2>(2 * f) - expected).norm(), 0.0, 1e-12) << "finger " << f;
  }
}

TEST(ControlTorques, SaturatesAtTheMotorLimitAndScalesDamping) {
  const HandGeometry h = Hand();
  ControlGains g;
  HandJoints q;
  ASSERT_TRUE(HandInverseKinematics(h, {0.12, 0.12}, {M_PI, 0.0}, &q));
  HandReference ref;
  ref.q_rad = q;
  ref.q_rad(1) += 1.0;  // 15 N m demanded
  EXPECT_DOUBLE_EQ(ControlTorques(h, g, At(0, q), ref)(1), g.torque_limit_Nm);
  ref.q_rad = q;
  ref.qdot_rad_per_s(2) = 1.0;
  ref.kd_scale[1] = 6.0;
  EXPECT_NEAR(ControlTorques(h, g, At(0, q), ref)(2), 6.0 * g.kd_Nm_s_per_rad, 1e-12);
}

TEST(SpinTask, WalksThroughThePhasesAndCatchesOnlyOnceTheTipsAreClear) {
  const HandGeometry h = Hand();
  const SpinParams p;
  const ReferenceProfile plan = PlanExpertMotion(h, p, NominalExpertStyle(p));
  const SpinTimeline& tl = plan.timeline;
  // a frame that predicts a trigger before the tips have let go must wait for them
  SpinTask task(h, p, plan, true, CatchPlan{30 * kDeg, 0.12});
  EXPECT_NEAR(task.arm_time_s(), tl.return_start_s + p.catching.arm_after_release_s, 1e-12);
  struct Probe { double t; HandPhase phase; };
  for (const Probe& pr : {Probe{0.1, HandPhase::kOpen}, Probe{0.3, HandPhase::kGrasp},
                          Probe{1.0, HandPhase::kWindUp}, Probe{1.9, HandPhase::kSpin},
                          Probe{2.07, HandPhase::kRelease}, Probe{2.1, HandPhase::kFreeRotation}}) {
    task.Step(At(pr.t, plan.At(pr.t).q_rad), nullptr);
    EXPECT_EQ(task.phase(), pr.phase) << "t = " << pr.t;
  }
  VisionFrame f;
  f.capture_time_s = 2.05;
  f.delivery_time_s = 2.13;
  f.angle_rad = 20 * kDeg;  // already past the 30 - 209 * 0.2 = -12 deg threshold
  f.detected = true;
  task.Step(At(2.13, plan.At(2.13).q_rad), &f);
  EXPECT_EQ(task.phase(), HandPhase::kFreeRotation);
  EXPECT_TRUE(std::isnan(task.fire_time_s()));
  // armed once the tips are clear: fires at once (late), and the catch starts closing
  const double arm = task.arm_time_s();
  task.Step(At(arm, plan.At(arm).q_rad), nullptr);
  EXPECT_EQ(task.phase(), HandPhase::kCatch);
  EXPECT_NEAR(task.fire_time_s(), arm, 1e-12);
  EXPECT_FALSE(task.finished());
}

TEST(SpinTask, TheCatchSqueezesAfterTouchAndFreezesThenHolds) {
  const HandGeometry h = Hand();
  const SpinParams p;
  const ReferenceProfile plan = PlanExpertMotion(h, p, NominalExpertStyle(p));
  SpinTask task(h, p, plan, true, CatchPlan{90 * kDeg, 0.12});
  VisionFrame f;
  f.capture_time_s = 2.30;
  f.delivery_time_s = 2.38;
  f.angle_rad = 89 * kDeg;
  f.detected = true;
  const double t0 = 2.38;
  HandReference ref = task.Step(At(t0, plan.At(t0).q_rad), &f);
  ASSERT_EQ(task.phase(), HandPhase::kCatch);
  EXPECT_DOUBLE_EQ(ref.f_N(0), 0.0) << "no squeeze before touch";
  // both tips touch 60 ms later; the squeeze ramps in over 20 ms, the targets freeze 75 ms after
  double t = t0;
  for (; t < t0 + 0.06; t += 0.001) task.Step(At(t, ref.q_rad), nullptr);
  HandSensors touching = At(t, ref.q_rad);
  touching.touch_N[0] = touching.touch_N[1] = 5.0;
  ref = task.Step(touching, nullptr);
  const double contact = t;
  for (; t < contact + 0.03; t += 0.001) {
    touching.t_s = t;
    ref = task.Step(touching, nullptr);
  }
  EXPECT_NEAR(ref.f_N(0), p.catching.squeeze_N, 1e-12);
  EXPECT_NEAR(ref.f_N(2), p.catching.squeeze_N, 1e-12);
  EXPECT_EQ(task.phase(), HandPhase::kCatch);
  for (; t < contact + 0.08; t += 0.001) {
    touching.t_s = t;
    ref = task.Step(touching, nullptr);
  }
  EXPECT_EQ(task.phase(), HandPhase::kHold);
  EXPECT_TRUE(task.finished());
  EXPECT_DOUBLE_EQ(ref.kd_scale[0], p.catching.hold_kd_scale);
  EXPECT_TRUE(ref.qdot_rad_per_s.isZero());
}

}  // namespace
}  // namespace hst::core
