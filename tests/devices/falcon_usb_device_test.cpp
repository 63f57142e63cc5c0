// FalconUsbDevice end to end against the emulated Falcon: firmware load (and its failures),
// homing with no force before it, positions that match the emulated grip, forces that push the
// grip the commanded way, buttons, LEDs, unplug / timeouts / silence -> fault with zero force.
#include "devices/falcon_usb_device.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include "devices/falcon_frames.h"
#include "devices/falcon_usb_emulator.h"
#include "devices/usb_transport.h"

namespace hst::dev {
namespace {

// a transport wrapper that fails one chosen call with a chosen status
class FlakyTransport : public UsbTransport {
 public:
  explicit FlakyTransport(FalconUsbEmulator* inner) : inner_(inner) {}
  long fail_write_at = -1, fail_read_at = -1;  // 0-based call numbers counted from Arm()
  int status = kUsbErrorTimeout;
  void Arm() { writes_ = reads_ = 0, armed_ = true; }

  int Open(int index) override { return inner_->Open(index); }
  void Close() override { inner_->Close(); }
  bool IsOpen() const override { return inner_->IsOpen(); }
  int ControlTransfer(std::uint8_t a, std::uint8_t b, std::uint16_t c, std::uint16_t d, std::uint8_t* e,
                      std::uint16_t f, unsigned g) override {
    return inner_->ControlTransfer(a, b, c, d, e, f, g);
  }
  int BulkWrite(const std::uint8_t* data, int length, int* transferred, unsigned timeout_ms) override {
    if (armed_ && writes_++ == fail_write_at) {
      *transferred = 0;
      return status;
    }
    return inner_->BulkWrite(data, length, transferred, timeout_ms);
  }
  int BulkRead(std::uint8_t* data, int capacity, int* transferred, unsigned timeout_ms) override {
    if (armed_ && reads_++ == fail_read_at) {
      *transferred = 0;
      return status;
    }
    return inner_->BulkRead(data, capacity, transferred, timeout_ms);
  }

 private:
  FalconUsbEmulator* inner_;
  long writes_ = 0, reads_ = 0;
  bool armed_ = false;
};

class FalconUsbDeviceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("hst_falcon_dev_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    firmware_ = (dir_ / "firmware.bin").string();
    std::ofstream out(firmware_, std::ios::binary);
    for (int i = 0; i < 700; ++i) out.put(static_cast<char>(i * 13));
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // a device on an emulator it does not own, so the test can look at the emulator
  std::unique_ptr<FalconUsbDevice> Make(FalconUsbEmulator* emu, FalconUsbOptions o = {}) {
    if (o.firmware_path.empty()) o.firmware_path = firmware_;
    o.homing_settle_s = 0.02;
    return std::make_unique<FalconUsbDevice>(o, std::make_unique<FlakyTransport>(emu));
  }

  // service the device until it is homed and settled
  static bool Home(FalconUsbDevice& dev, DeviceState* s, int max_loops = 200000) {
    for (int k = 0; k < max_loops; ++k) {
      dev.Read(s);
      dev.WriteForce(Eigen::Vector3d::Zero());
      if (s->health == DeviceHealth::kOk) return true;
      if (s->health == DeviceHealth::kFault) return false;
    }
    return false;
  }

  std::filesystem::path dir_;
  std::string firmware_;
};

TEST_F(FalconUsbDeviceTest, UploadsFirmwareHomesAndTracksTheGrip) {
  FalconUsbEmulator emu;
  auto dev = Make(&emu);
  std::string error;
  ASSERT_TRUE(dev->Open(&error)) << error;
  EXPECT_TRUE(dev->firmware_was_uploaded());
  EXPECT_TRUE(emu.firmware_running());
  EXPECT_EQ(emu.uploaded_image().size(), 700u);

  DeviceState s;
  ASSERT_TRUE(dev->Read(&s));
  EXPECT_EQ(s.health, DeviceHealth::kHoming);
  EXPECT_EQ(emu.last_command().leds, kFalconLedRed);
  EXPECT_TRUE(emu.last_command().homing_mode);

  // forces asked for during homing are not sent
  for (int k = 0; k < 200; ++k) {
    dev->Read(&s);
    dev->WriteForce(Eigen::Vector3d(2.0, 0, 0));
    ASSERT_EQ(emu.last_command().motor, (std::array<std::int16_t, 3>{0, 0, 0}));
  }

  ASSERT_TRUE(Home(*dev, &s));
  EXPECT_TRUE(emu.homed());
  EXPECT_EQ(dev->homing_state(), FalconHomingState::kHomed);
  dev->Read(&s);
  EXPECT_EQ(emu.last_command().leds, kFalconLedGreen);
  // the reported position is the emulated grip's, to encoder resolution
  EXPECT_LT((s.p_D_m - FalconPositionNToD(emu.grip_p_N_m())).norm(), 1e-4);
  EXPECT_EQ(dev->stats().bad_frames, 0u);
}

TEST_F(FalconUsbDeviceTest, ForcesPushTheGripTheCommandedWay) {
  FalconUsbEmulator emu;
  auto dev = Make(&emu);
  std::string error;
  ASSERT_TRUE(dev->Open(&error)) << error;
  DeviceState s;
  ASSERT_TRUE(Home(*dev, &s));
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      // let the grip come to rest at the hand, then push for 0.3 s of device time
      for (int k = 0; k < 1500; ++k) {
        dev->Read(&s);
        dev->WriteForce(Eigen::Vector3d::Zero());
      }
      const Eigen::Vector3d start = s.p_D_m;
      const Eigen::Vector3d f = sign * 1.5 * Eigen::Vector3d::Unit(axis);
      for (int k = 0; k < 300; ++k) {
        dev->Read(&s);
        dev->WriteForce(f);
      }
      // the motors produced the requested force (frame N), up to command rounding (1e-4 N·m)
      EXPECT_LT((emu.motor_force_N_N() - FalconVectorDToN(f)).norm(), 5e-3) << "axis " << axis;
      const Eigen::Vector3d moved = s.p_D_m - start;
      EXPECT_GT(sign * moved[axis], 0.004) << "axis " << axis << " sign " << sign;
      EXPECT_LT(std::abs(moved[(axis + 1) % 3]), 0.25 * std::abs(moved[axis]));
    }
  }
}

TEST_F(FalconUsbDeviceTest, HugeForcesAreCappedAndNeverWrap) {
  FalconUsbEmulator emu;
  auto dev = Make(&emu);
  std::string error;
  ASSERT_TRUE(dev->Open(&error)) << error;
  DeviceState s;
  ASSERT_TRUE(Home(*dev, &s));
  const Eigen::Vector3d f(1e9, -3e9, 2e9);
  dev->Read(&s);
  dev->WriteForce(f);
  dev->Read(&s);
  // capped at 8 N along the same direction
  EXPECT_NEAR(emu.motor_force_N_N().norm(), 8.0, 0.01);
  EXPECT_GT(emu.motor_force_N_N().normalized().dot(FalconVectorDToN(f).normalized()), 0.9999);
  // NaN sends zero
  dev->WriteForce(Eigen::Vector3d(std::nan(""), 0, 0));
  dev->Read(&s);
  EXPECT_EQ(emu.last_command().motor, (std::array<std::int16_t, 3>{0, 0, 0}));
}

TEST_F(FalconUsbDeviceTest, ButtonsAndUserLeds) {
  FalconEmulatorOptions o;
  o.buttons = kFalconButtonCenter | kFalconButtonMinus;
  FalconUsbEmulator emu(o);
  auto dev = Make(&emu);
  std::string error;
  ASSERT_TRUE(dev->Open(&error)) << error;
  DeviceState s;
  ASSERT_TRUE(Home(*dev, &s));
  EXPECT_EQ(s.buttons, static_cast<std::uint32_t>(kFalconButtonCenter | kFalconButtonMinus));
  dev->SetLeds(kFalconLedBlue);
  dev->Read(&s);
  EXPECT_EQ(emu.last_command().leds, kFalconLedBlue);
}

TEST_F(FalconUsbDeviceTest, CloseSendsZeroForceAndLedsOff) {
  FalconUsbEmulator emu;
  auto dev = Make(&emu);
  std::string error;
  ASSERT_TRUE(dev->Open(&error)) << error;
  DeviceState s;
  ASSERT_TRUE(Home(*dev, &s));
  dev->Read(&s);
  dev->WriteForce(Eigen::Vector3d(0, 0, 2.0));
  dev->Read(&s);
  ASSERT_NE(emu.last_command().motor, (std::array<std::int16_t, 3>{0, 0, 0}));
  dev->Close();
  EXPECT_EQ(emu.last_command().motor, (std::array<std::int16_t, 3>{0, 0, 0}));
  EXPECT_EQ(emu.last_command().leds, 0);
  EXPECT_FALSE(emu.IsOpen());
  EXPECT_FALSE(dev->Read(&s));
  EXPECT_EQ(s.health, DeviceHealth::kClosed);
  dev->Close();  // twice is fine
}

TEST_F(FalconUsbDeviceTest, UnplugFaultsAndSendsNothingMore) {
  FalconUsbEmulator emu;
  auto dev = Make(&emu);
  std::string error;
  ASSERT_TRUE(dev->Open(&error)) << error;
  DeviceState s;
  ASSERT_TRUE(Home(*dev, &s));
  dev->WriteForce(Eigen::Vector3d(1.0, 0, 0));
  emu.Unplug();
  EXPECT_FALSE(dev->Read(&s));
  EXPECT_EQ(s.health, DeviceHealth::kFault);
  EXPECT_NE(std::string(s.fault_reason).find("unplugged"), std::string::npos);
  const long packets = emu.command_packets();
  dev->WriteForce(Eigen::Vector3d(1.0, 0, 0));
  EXPECT_FALSE(dev->Read(&s));
  EXPECT_EQ(s.health, DeviceHealth::kFault);
  EXPECT_EQ(emu.command_packets(), packets);
  dev->Close();
}

TEST_F(FalconUsbDeviceTest, UnplugMidStreamAfterAGivenPacket) {
  FalconEmulatorOptions o;
  o.firmware_running = true;
  o.unplug_after_packets = 300;
  FalconUsbEmulator emu(o);
  auto dev = Make(&emu);
  std::string error;
  ASSERT_TRUE(dev->Open(&error)) << error;
  DeviceState s;
  int fresh = 0;
  while (dev->Read(&s)) ++fresh;
  EXPECT_EQ(s.health, DeviceHealth::kFault);
  EXPECT_GT(fresh, 250);
  EXPECT_NE(std::string(s.fault_reason).find("unplugged"), std::string::npos);
}

TEST_F(FalconUsbDeviceTest, TimedOutTransfersFaultAndZeroTheForce) {
  for (bool on_read : {false, true}) {
    FalconUsbEmulator emu;
    FalconUsbOptions o;
    o.firmware_path = firmware_;
    o.homing_settle_s = 0.02;
    auto flaky = std::make_unique<FlakyTransport>(&emu);
    FlakyTransport* f = flaky.get();
    FalconUsbDevice dev(o, std::move(flaky));
    std::string error;
    ASSERT_TRUE(dev.Open(&error)) << error;
    DeviceState s;
    ASSERT_TRUE(Home(dev, &s));
    dev.Read(&s);
    dev.WriteForce(Eigen::Vector3d(0, 2.0, 0));
    (on_read ? f->fail_read_at : f->fail_write_at) = 0;
    f->Arm();
    EXPECT_FALSE(dev.Read(&s));
    EXPECT_EQ(s.health, DeviceHealth::kFault);
    EXPECT_NE(std::string(s.fault_reason).find("timed out"), std::string::npos) << s.fault_reason;
    // the device is still there: the fault path told it zero force at once
    EXPECT_EQ(emu.last_command().motor, (std::array<std::int16_t, 3>{0, 0, 0}));
  }
}

TEST_F(FalconUsbDeviceTest, AFalconWhoseEveryReplyIsCorruptDoesNotOpen) {
  FalconEmulatorOptions o;
  o.firmware_running = true;
  o.corrupt_every = 1;
  FalconUsbEmulator emu(o);
  auto dev = Make(&emu);
  std::string error;
  // no valid reply: firmware looks absent, and the (emulated) upload cannot fix replies either
  EXPECT_FALSE(dev->Open(&error));
}

TEST_F(FalconUsbDeviceTest, OccasionalCorruptRepliesAreResynchronised) {
  FalconEmulatorOptions o;
  o.firmware_running = true;
  o.corrupt_every = 3;
  FalconUsbEmulator emu(o);
  FalconUsbOptions opts;
  opts.max_failed_loops = 20;
  auto dev = Make(&emu, opts);
  std::string error;
  ASSERT_TRUE(dev->Open(&error)) << error;
  DeviceState s;
  for (int loops = 0; loops < 3000; ++loops) {
    dev->Read(&s);
    ASSERT_NE(s.health, DeviceHealth::kFault) << s.fault_reason;
  }
  EXPECT_GT(dev->stats().bad_frames, 500u);
  EXPECT_GT(dev->stats().reports, 1500u);
}

TEST_F(FalconUsbDeviceTest, FirmwareThatStopsAnsweringFaults) {
  FalconEmulatorOptions o;
  o.firmware_running = true;
  FalconUsbEmulator emu(o);
  FalconUsbOptions opts;
  opts.max_failed_loops = 10;
  auto dev = Make(&emu, opts);
  std::string error;
  ASSERT_TRUE(dev->Open(&error)) << error;
  DeviceState s;
  ASSERT_TRUE(dev->Read(&s));
  // a DSP reset (DTR high) stops the firmware: the Falcon goes quiet
  emu.ControlTransfer(0x40, 1, 0x0101, 0, nullptr, 0, 100);
  int k = 0;
  while (s.health != DeviceHealth::kFault && k++ < 100) dev->Read(&s);
  EXPECT_EQ(s.health, DeviceHealth::kFault);
  EXPECT_NE(std::string(s.fault_reason).find("stopped answering"), std::string::npos) << s.fault_reason;
  EXPECT_LE(k, 11);
}

TEST_F(FalconUsbDeviceTest, FirmwareLoadThatNeedsRetriesSucceeds) {
  FalconEmulatorOptions o;
  o.silent_handshakes = 150;   // attempt 1 (100 tries) stays unanswered
  o.corrupt_echo_attempts = 2; // attempt 2 gets a corrupted echo
  FalconUsbEmulator emu(o);
  auto dev = Make(&emu);
  std::string error;
  ASSERT_TRUE(dev->Open(&error)) << error;
  EXPECT_EQ(emu.upload_attempts(), 3);
  bool saw_attempt_3 = false;
  for (const auto& line : dev->open_log()) saw_attempt_3 |= line.find("loaded on attempt 3") != std::string::npos;
  EXPECT_TRUE(saw_attempt_3);
}

TEST_F(FalconUsbDeviceTest, FirmwarePathCanComeFromTheEnvironment) {
  ::setenv("HST_FALCON_FIRMWARE", firmware_.c_str(), 1);
  FalconUsbEmulator emu;
  FalconUsbOptions o;  // no path, as from the device string "falcon:0"
  FalconUsbDevice dev(o, std::make_unique<FlakyTransport>(&emu));
  std::string error;
  EXPECT_TRUE(dev.Open(&error)) << error;
  EXPECT_EQ(emu.uploaded_image().size(), 700u);
  ::unsetenv("HST_FALCON_FIRMWARE");
}

TEST_F(FalconUsbDeviceTest, OpenErrorsAreSentencesForTheUser) {
  ::unsetenv("HST_FALCON_FIRMWARE");
  std::string error;
  {
    FalconUsbEmulator emu;
    FalconUsbOptions o;
    o.firmware_path = "";
    FalconUsbDevice dev(o, std::make_unique<FlakyTransport>(&emu));
    EXPECT_FALSE(dev.Open(&error));
    EXPECT_NE(error.find("--firmware"), std::string::npos) << error;
    EXPECT_NE(error.find("HST_FALCON_FIRMWARE"), std::string::npos) << error;
    EXPECT_NE(error.find("does not ship"), std::string::npos) << error;
  }
  {
    FalconUsbEmulator emu;
    FalconUsbOptions o;
    o.firmware_path = (dir_ / "missing.bin").string();
    FalconUsbDevice dev(o, std::make_unique<FlakyTransport>(&emu));
    EXPECT_FALSE(dev.Open(&error));
    EXPECT_NE(error.find("missing.bin"), std::string::npos) << error;
  }
  {
    FalconEmulatorOptions eo;
    eo.permission_denied = true;
    FalconUsbEmulator emu(eo);
    auto dev = Make(&emu);
    EXPECT_FALSE(dev->Open(&error));
    EXPECT_NE(error.find("udev rule"), std::string::npos) << error;
  }
  {
    FalconUsbEmulator emu;
    FalconUsbOptions o;
    o.index = 1;
    auto dev = Make(&emu, o);
    EXPECT_FALSE(dev->Open(&error));
    EXPECT_NE(error.find("no Novint Falcon found at index 1"), std::string::npos) << error;
  }
  {
    FalconEmulatorOptions eo;
    eo.silent_handshakes = 1000000;
    FalconUsbEmulator emu(eo);
    FalconUsbOptions o;
    o.firmware_attempts = 2;
    auto dev = Make(&emu, o);
    EXPECT_FALSE(dev->Open(&error));
    EXPECT_NE(error.find("after 2 attempts"), std::string::npos) << error;
    EXPECT_NE(error.find("plug them back in"), std::string::npos) << error;
  }
}

TEST_F(FalconUsbDeviceTest, RunningFirmwareIsNotUploadedAgain) {
  FalconEmulatorOptions o;
  o.firmware_running = true;
  FalconUsbEmulator emu(o);
  FalconUsbOptions opts;
  opts.firmware_path = "/nonexistent";  // never needed
  auto dev = Make(&emu, opts);
  std::string error;
  ASSERT_TRUE(dev->Open(&error)) << error;
  EXPECT_FALSE(dev->firmware_was_uploaded());
  EXPECT_EQ(emu.upload_attempts(), 0);
}

TEST_F(FalconUsbDeviceTest, SpecIsTheReachableWorkspace) {
  FalconUsbEmulator emu;
  auto dev = Make(&emu);
  const DeviceSpec spec = dev->Spec();
  EXPECT_DOUBLE_EQ(spec.max_force_N, 8.0);
  EXPECT_DOUBLE_EQ(spec.max_stiffness_N_per_m, 3000.0);
  EXPECT_TRUE(spec.workspace_max_D_m.isApprox(Eigen::Vector3d::Constant(0.04)));
}

}  // namespace
}  // namespace hst::dev
