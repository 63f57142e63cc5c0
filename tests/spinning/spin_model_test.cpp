#include "devices/spinning/spin_model.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "core/error.h"

namespace hst::spin {
namespace {

TEST(SpinModel, ReadsTheGeometryBackFromTheMjcf) {
  const SpinModel model;
  const core::HandGeometry& h = model.hand();
  EXPECT_DOUBLE_EQ(h.disk_radius_m, 0.10);
  EXPECT_DOUBLE_EQ(h.tip_radius_m, 0.012);
  EXPECT_NEAR(h.disk_inertia_kg_m2, 0.057, 1e-12);
  EXPECT_DOUBLE_EQ(h.fingers[0].base_W_m.x(), -0.17);
  EXPECT_DOUBLE_EQ(h.fingers[1].base_W_m.y(), -0.08);
  EXPECT_DOUBLE_EQ(h.fingers[0].l1_m, 0.10);
  EXPECT_DOUBLE_EQ(h.fingers[1].l2_m, 0.10);
  EXPECT_EQ(h.fingers[0].elbow_sign, -1.0);
  EXPECT_EQ(h.fingers[1].elbow_sign, 1.0);
  EXPECT_DOUBLE_EQ(model.timestep_s(), 0.001);
}

TEST(SpinModel, ForceSensorsReportTheForceOnTheDiskInWorldAxes) {
  // press the right tip into the disk from the right with the motors; the sensor must see a
  // push towards -x (into the disk), and the touch sensor its magnitude
  SpinModel model;
  core::HandJoints q;
  ASSERT_TRUE(core::HandInverseKinematics(model.hand(), {0.1125, 0.1125}, {M_PI, 0.0}, &q));
  model.Reset(q);
  core::HandJoints tau = core::HandJoints::Zero();
  const Eigen::Matrix2d J = core::FingerJacobian(model.hand().fingers[1], q.segment<2>(2));
  tau.segment<2>(2) = J.transpose() * Eigen::Vector2d(-5.0, 0.0);
  for (int i = 0; i < 300; ++i) {
    model.SetTorques(tau);
    model.Step();
  }
  const core::HandSensors s = model.ReadSensors();
  EXPECT_NEAR(s.tip_force_W_N[1].x(), -5.0, 0.3);
  EXPECT_NEAR(s.tip_force_W_N[1].y(), 0.0, 0.3);
  EXPECT_NEAR(s.touch_N[1], 5.0, 0.3);
  EXPECT_NEAR(s.touch_N[0], 0.0, 1e-9);
}

TEST(SpinModel, ABadModelFileIsAnInputErrorNamingTheFile) {
  EXPECT_THROW(SpinModel("/nonexistent/hand.xml"), core::InputError);
  const std::string path = ::testing::TempDir() + "/no_sensors.xml";
  std::ofstream(path) << "<mujoco><worldbody><body name='disk'><joint name='disk'/>"
                         "<geom type='sphere' size='0.1'/></body></worldbody></mujoco>";
  try {
    SpinModel m(path);
    FAIL() << "a model without the hand must be rejected";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_sensors.xml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("f1_j1"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace hst::spin
