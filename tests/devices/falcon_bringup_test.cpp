// The bring-up procedure against the emulated Falcon: a healthy device passes every step; a
// missing homing gesture, reversed motors and an unplug stop it at the right step with advice.
#include "devices/falcon_bringup.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "devices/falcon_usb_device.h"
#include "devices/falcon_usb_emulator.h"

namespace hst::dev {
namespace {

struct Bench {
  explicit Bench(FalconEmulatorOptions o = {}) {
    firmware = (std::filesystem::temp_directory_path() /
                ("hst_bringup_fw_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())))
                   .string();
    std::ofstream(firmware, std::ios::binary) << std::string(300, '\x5a');
    auto emulator = std::make_unique<FalconUsbEmulator>(o);
    emu = emulator.get();
    FalconUsbOptions d;
    d.firmware_path = firmware;
    d.homing_settle_s = 0.05;
    device = std::make_unique<FalconUsbDevice>(d, std::move(emulator));
  }
  ~Bench() { std::filesystem::remove(firmware); }
  std::string firmware;
  FalconUsbEmulator* emu = nullptr;
  std::unique_ptr<FalconUsbDevice> device;
};

const FalconBringupStep* Find(const FalconBringupReport& r, const std::string& name) {
  for (const auto& s : r.steps)
    if (s.name == name) return &s;
  return nullptr;
}

TEST(FalconBringup, AHealthyFalconPassesEveryStep) {
  Bench b;
  std::vector<std::string> lines;
  const FalconBringupReport r = RunFalconBringup(*b.device, {}, [&](const std::string& l) { lines.push_back(l); });
  ASSERT_TRUE(r.ok) << r.stopped_at << ": " << r.advice;
  std::vector<std::string> names;
  for (const auto& s : r.steps) {
    names.push_back(s.name);
    EXPECT_NE(s.status, "failed") << s.name << ": " << s.detail;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"open", "homing", "zero_force", "force_+x", "force_-x", "force_+y",
                                             "force_-y", "force_+z", "force_-z", "loop_rate", "close"}));
  // the loosely held emulated grip moves the way it is pushed
  for (const char* axis : {"force_+x", "force_-x", "force_+y", "force_-y", "force_+z", "force_-z"}) {
    const FalconBringupStep* s = Find(r, axis);
    ASSERT_NE(s, nullptr);
    EXPECT_GT(s->figures.at(0).second, 0.002) << axis;
  }
  EXPECT_FALSE(b.emu->IsOpen());
  EXPECT_EQ(b.emu->last_command().motor, (std::array<std::int16_t, 3>{0, 0, 0}));
  bool prompted = false;
  for (const auto& l : lines) prompted |= l.find("pull the grip all the way out") != std::string::npos;
  EXPECT_TRUE(prompted);
}

TEST(FalconBringup, AnUncompletedHomingGestureStopsWithAdvice) {
  FalconEmulatorOptions o;
  o.user_homes = false;
  Bench b(o);
  FalconBringupOptions opts;
  opts.homing_timeout_s = 0.2;
  const FalconBringupReport r = RunFalconBringup(*b.device, opts);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.stopped_at, "homing");
  EXPECT_NE(r.steps.back().detail.find("not completed"), std::string::npos);
  EXPECT_NE(r.advice.find("pull the grip all the way out"), std::string::npos);
  EXPECT_EQ(r.steps.size(), 2u);
}

TEST(FalconBringup, ReversedMotorsAreCaughtByTheForceCheck) {
  FalconEmulatorOptions o;
  o.reversed_motors = true;
  Bench b(o);
  const FalconBringupReport r = RunFalconBringup(*b.device);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.stopped_at, "force_+x");
  EXPECT_NE(r.steps.back().detail.find("the other way"), std::string::npos) << r.steps.back().detail;
  EXPECT_NE(r.advice.find("sign"), std::string::npos);
  EXPECT_EQ(b.emu->last_command().motor, (std::array<std::int16_t, 3>{0, 0, 0}));
}

TEST(FalconBringup, AnUnplugStopsAtTheStepItHappensIn) {
  Bench b;
  // pull the cable as the first force check begins
  const FalconBringupReport r = RunFalconBringup(*b.device, {}, [&](const std::string& line) {
    if (line.rfind("pushing", 0) == 0) b.emu->Unplug();
  });
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.stopped_at, "force_+x");
  EXPECT_NE(r.steps.back().detail.find("unplugged"), std::string::npos) << r.steps.back().detail;
  EXPECT_NE(r.advice.find("USB cable"), std::string::npos);
}

TEST(FalconBringup, OpenFailuresStopAtOpen) {
  FalconEmulatorOptions o;
  o.permission_denied = true;
  Bench b(o);
  const FalconBringupReport r = RunFalconBringup(*b.device);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.stopped_at, "open");
  EXPECT_NE(r.advice.find("udev"), std::string::npos);
}

}  // namespace
}  // namespace hst::dev
