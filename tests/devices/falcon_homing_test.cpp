// The homing state machine: red until homed, settle before forces, back to homing when lost.
#include "devices/falcon_homing.h"

#include <gtest/gtest.h>

#include "devices/falcon_packet.h"

namespace hst::dev {
namespace {

TEST(FalconHoming, WalksFromUnhomedToHomedWithASettleDelay) {
  FalconHoming h(0.5);
  EXPECT_EQ(h.state(), FalconHomingState::kUnhomed);
  EXPECT_FALSE(h.HomingBit());
  EXPECT_FALSE(h.Update(kFalconAllHomed, 0.0));  // ignored before Start
  EXPECT_EQ(h.state(), FalconHomingState::kUnhomed);

  h.Start(1.0);
  EXPECT_EQ(h.state(), FalconHomingState::kHoming);
  EXPECT_TRUE(h.HomingBit());
  EXPECT_EQ(h.Leds(), kFalconLedRed);
  EXPECT_NE(std::string(h.Prompt()).find("pull the grip all the way out"), std::string::npos);

  // partial homing is not homing
  EXPECT_FALSE(h.Update(0x3, 2.0));
  EXPECT_FALSE(h.Update(0x5, 2.1));
  EXPECT_EQ(h.state(), FalconHomingState::kHoming);
  EXPECT_NEAR(h.HomingElapsed(2.1), 1.1, 1e-12);

  EXPECT_TRUE(h.Update(kFalconAllHomed, 3.0));  // the coordinate jump happens here
  EXPECT_EQ(h.state(), FalconHomingState::kSettling);
  EXPECT_EQ(h.Leds(), kFalconLedGreen);
  EXPECT_FALSE(h.ForcesAllowed());
  EXPECT_TRUE(h.HomingBit());

  EXPECT_FALSE(h.Update(kFalconAllHomed, 3.49));
  EXPECT_FALSE(h.ForcesAllowed());
  EXPECT_FALSE(h.Update(kFalconAllHomed, 3.5));
  EXPECT_TRUE(h.ForcesAllowed());
  EXPECT_EQ(h.state(), FalconHomingState::kHomed);
}

TEST(FalconHoming, LosingABitStopsForcesAndRestartsHoming) {
  FalconHoming h(0.1);
  h.Start(0.0);
  h.Update(kFalconAllHomed, 1.0);
  h.Update(kFalconAllHomed, 1.2);
  ASSERT_TRUE(h.ForcesAllowed());
  EXPECT_FALSE(h.Update(0x6, 1.3));
  EXPECT_EQ(h.state(), FalconHomingState::kHoming);
  EXPECT_FALSE(h.ForcesAllowed());
  EXPECT_EQ(h.Leds(), kFalconLedRed);
  // and a fresh settle period is needed
  EXPECT_TRUE(h.Update(kFalconAllHomed, 2.0));
  EXPECT_FALSE(h.ForcesAllowed());
  h.Update(kFalconAllHomed, 2.1);
  EXPECT_TRUE(h.ForcesAllowed());
}

TEST(FalconHoming, ResetGoesBackToUnhomed) {
  FalconHoming h;
  h.Start(0.0);
  h.Update(kFalconAllHomed, 0.0);
  h.Reset();
  EXPECT_EQ(h.state(), FalconHomingState::kUnhomed);
  EXPECT_EQ(h.Leds(), 0);
  EXPECT_STREQ(FalconHomingStateName(h.state()), "unhomed");
}

}  // namespace
}  // namespace hst::dev
