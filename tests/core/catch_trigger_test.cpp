#include "core/catch_trigger.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/catch_delay_ilc.h"
#include "core/vision_channel.h"

namespace hst::core {
namespace {

constexpr double kDeg = M_PI / 180.0;

// a disk coasting at omega from angle a0 at t = 0, seen by a 12.5 Hz camera with 80 ms latency
VisionFrame Frame(double capture_s, double a0, double omega) {
  VisionFrame f;
  f.capture_time_s = capture_s;
  f.delivery_time_s = capture_s + 0.08;
  f.angle_rad = a0 + omega * capture_s;
  f.detected = true;
  return f;
}

TEST(CatchTrigger, FiresWhenTheInterpolatedMeasurementReachesEquation5_1) {
  CatchTriggerConfig c;
  c.target_rad = 90 * kDeg;
  c.vision_delay_s = 0.08;
  c.catch_delay_s = 0.12;
  c.fit_frames = 4;
  CatchTrigger trigger(c);
  const double omega = 209 * kDeg;
  for (int k = 0; k < 4; ++k) trigger.AddFrame(Frame(0.08 * k, 0.0, omega));
  EXPECT_NEAR(trigger.SpeedEstimate(), omega, 1e-9);
  // measured angle = true angle 80 ms ago, so phi_bar(t) = omega (t - 0.08)
  EXPECT_NEAR(*trigger.MeasuredAngleAt(0.3), omega * 0.22, 1e-9);
  EXPECT_NEAR(trigger.ThresholdRad(), 90 * kDeg - omega * 0.2, 1e-12);
  // omega (t - T_v) = phi_d - omega (T_v + T_a)  =>  t = phi_d / omega - T_a
  const double t_fire = 90.0 / 209.0 - 0.12;
  EXPECT_NEAR(*trigger.PredictedFireTime(), t_fire, 1e-9);
  EXPECT_FALSE(trigger.ShouldFire(t_fire - 0.001));
  EXPECT_TRUE(trigger.ShouldFire(t_fire + 0.001));
}

TEST(CatchTrigger, TheLineFitAveragesOutFrameNoise) {
  CatchTriggerConfig c;
  c.target_rad = 120 * kDeg;
  c.fit_frames = 4;
  CatchTrigger trigger(c);
  const double omega = 200 * kDeg, noise[4] = {0.15, -0.15, -0.15, 0.15};
  for (int k = 0; k < 4; ++k) {
    VisionFrame f = Frame(0.08 * k, 0.0, omega);
    f.angle_rad += noise[k] * kDeg;
    trigger.AddFrame(f);
  }
  // symmetric noise leaves the slope exact; a two-frame difference would be 0.3 deg / 80 ms off
  EXPECT_NEAR(trigger.SpeedEstimate(), omega, 1e-9);
}

TEST(CatchTrigger, OneFrameUsesTheNominalSpeed) {
  CatchTriggerConfig c;
  c.target_rad = 90 * kDeg;
  c.nominal_speed_rad_per_s = 209 * kDeg;
  CatchTrigger trigger(c);
  EXPECT_FALSE(trigger.PredictedFireTime().has_value());
  EXPECT_FALSE(trigger.ShouldFire(100.0));
  trigger.AddFrame(Frame(0.0, 10 * kDeg, 300 * kDeg));
  EXPECT_NEAR(trigger.SpeedEstimate(), 209 * kDeg, 1e-12);
  EXPECT_NEAR(*trigger.MeasuredAngleAt(0.08 + 0.1), 10 * kDeg + 209 * kDeg * 0.1, 1e-12);
}

TEST(CatchTrigger, IgnoresUndetectedFramesAndFramesBeforeTheRelease) {
  CatchTriggerConfig c;
  c.fit_start_s = 1.0;
  CatchTrigger trigger(c);
  trigger.AddFrame(Frame(0.96, 0.0, 1.0));  // captured while still in the fingers
  VisionFrame lost = Frame(1.04, 0.0, 1.0);
  lost.detected = false;
  trigger.AddFrame(lost);
  EXPECT_EQ(trigger.frames_used(), 0);
  trigger.AddFrame(Frame(1.12, 0.0, 1.0));
  EXPECT_EQ(trigger.frames_used(), 1);
}

TEST(CatchDelayIlc, TheConvergentSignContractsByOneMinusGammaOmega) {
  // plant: phi_final = phi_d + omega (T_true - T_a), omega in deg/s
  const double omega = 209.0, t_true = 0.129, gamma = 0.001;
  CatchDelayIlc ilc(gamma, 0.05, 90.0);
  double previous_error = 0.0;
  for (int k = 0; k < 20; ++k) {
    const double final_deg = 90.0 + omega * (t_true - ilc.delay_s());
    const double error = final_deg - 90.0;
    if (k > 0) {
      EXPECT_NEAR(error / previous_error, 1.0 - gamma * omega, 1e-12);
    }
    previous_error = error;
    ilc.Update(final_deg);
  }
  EXPECT_NEAR(ilc.delay_s(), t_true, 0.001);
  EXPECT_TRUE(ilc.Converged(1.0, 3));
  ASSERT_EQ(ilc.history().size(), 20u);
  EXPECT_NEAR(ilc.history()[0].delay_s, 0.05, 1e-15);
  EXPECT_NEAR(ilc.history()[0].error_deg, omega * (t_true - 0.05), 1e-12);
}

TEST(CatchDelayIlc, TheSignAsPrintedInTheThesisDiverges) {
  // T_a <- T_a + Gamma (phi_d - phi_final) on the same plant grows the error by (1 + Gamma omega)
  const double omega = 209.0, t_true = 0.129, gamma = 0.001;
  double t_a = 0.05, first = 0.0, last = 0.0;
  for (int k = 0; k < 20; ++k) {
    const double error = omega * (t_true - t_a);
    if (k == 0) first = std::abs(error);
    last = std::abs(error);
    t_a += gamma * (-error);
  }
  EXPECT_GT(last, 10.0 * first);
}

TEST(VisionChannel, SamplesAt12_5HzAndDeliversAfterTheLatency) {
  VisionChannel cam(12.5, 0.08, 0.001);
  EXPECT_NEAR(cam.period_s(), 0.08, 1e-12);
  EXPECT_NEAR(cam.latency_s(), 0.08, 1e-12);
  int captures = 0;
  for (long step = 0; step < 1000; ++step) {
    if (cam.CaptureDue(step)) {
      ++captures;
      VisionFrame f;
      f.capture_time_s = step * 0.001;
      f.angle_rad = static_cast<double>(step);
      cam.Push(f);
    }
    if (const auto got = cam.PopDelivered(step)) {
      EXPECT_EQ(step - static_cast<long>(got->angle_rad), 80) << "delivered 80 steps after capture";
      EXPECT_NEAR(got->delivery_time_s, step * 0.001, 1e-12);
    }
  }
  EXPECT_EQ(captures, 13);  // t = 0, 0.08, ..., 0.96
}

}  // namespace
}  // namespace hst::core
