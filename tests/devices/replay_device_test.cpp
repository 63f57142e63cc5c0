// Replay: recordings and demo sets played back as device input, the round trip through the servo
// loop and the recorder, and the scripted expert made from a device string.
#include "devices/replay_device.h"

#include <gtest/gtest.h>

#include <fstream>
#include <memory>

#include "core/error.h"
#include "core/gesture.h"
#include "devices/device_factory.h"
#include "devices/expert_hand.h"
#include "devices/recorder.h"
#include "devices/servo_loop.h"
#include "devices/simulated_falcon.h"
#include "tests/devices/operator_test_support.h"
#include "tests/devices/recording_test_support.h"

namespace hst::dev {
namespace {

using testing::TempFolder;

std::string ErrorOf(const std::string& path, int demo = 0) {
  try {
    LoadReplayTrack(path, demo);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

// record what the loop sees while the device's record button is held; returns the file
std::string RecordPress(HapticDevice& device, const TempFolder& dir, bool perform) {
  RecorderOptions ro;
  ro.writer_thread = false;
  Recorder recorder(ro);
  ServoLoop loop(device);
  loop.AttachRecorder(&recorder);
  recorder.ArmButton(dir.path().string());
  if (perform) {
    OperatorCommand command;
    command.type = OperatorCommandType::kPerform;
    loop.Send(ServoCommand::Operator(command));
  }
  for (int k = 0; k < 30000 && recorder.counters().files_completed == 0; ++k) {
    loop.Step(0.001);
    recorder.Pump();
  }
  EXPECT_EQ(recorder.counters().files_completed, 1);
  return recorder.last_file();
}

TEST(ReplayDevice, ReadsADemoSetAndPicksOneDemo) {
  TempFolder dir("replay_set");
  std::ofstream(dir / "set.csv") << "demo,t,x,y,z\n1,0,0,0,0\n1,1,0.01,0,0\n2,0,0,0,0\n2,0.5,0,0.02,0\n2,1,0,0.04,0\n";
  const ReplayTrack track = LoadReplayTrack(dir / "set.csv", 2);
  EXPECT_EQ(track.t_s.size(), 3);
  EXPECT_DOUBLE_EQ(track.p_D_m(2, 1), 0.04);
  // finite-difference velocities: 0.04 m/s along y everywhere
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(track.v_D_m_per_s(i, 1), 0.04, 1e-12);
  // a set without a buttons column holds the record button throughout
  EXPECT_EQ(track.buttons, (std::vector<std::uint32_t>{4, 4, 4}));
  EXPECT_EQ(track.source, dir / "set.csv#2");
}

TEST(ReplayDevice, ErrorsNameTheFileAndWhatIsWrong) {
  TempFolder dir("replay_errors");
  std::ofstream(dir / "set.csv") << "demo,t,x,y,z\n1,0,0,0,0\n1,1,0,0,0\n2,0,0,0,0\n2,1,0,0,0\n";
  EXPECT_NE(ErrorOf(dir / "set.csv").find("holds 2 demos; pick one"), std::string::npos) << ErrorOf(dir / "set.csv");
  EXPECT_NE(ErrorOf(dir / "set.csv", 3).find("no demo 3"), std::string::npos);
  std::ofstream(dir / "flat.csv") << "t,a,b\n0,1,2\n1,2,3\n";
  EXPECT_NE(ErrorOf(dir / "flat.csv").find("needs the columns x, y, z (the file has: t, a, b)"), std::string::npos);
  std::ofstream(dir / "buttons.csv") << "t,x,y,z,buttons\n0,0,0,0,0\n0.001,0,0,0,1.5\n";
  const std::string buttons = ErrorOf(dir / "buttons.csv");
  EXPECT_NE(buttons.find("buttons.csv:3: buttons must be a whole number"), std::string::npos) << buttons;
  EXPECT_NE(ErrorOf(dir / "missing.csv").find("missing.csv"), std::string::npos);
}

TEST(ReplayDevice, PlaysTheTrackInLoopTimeThenHoldsStillWithNoButton) {
  ReplayTrack track;
  track.source = "test";
  track.t_s = Eigen::Vector3d(0.0, 0.1, 0.2);
  track.p_D_m = Eigen::MatrixXd::Zero(3, 3);
  track.p_D_m.col(0) << 0.0, 0.01, 0.03;
  track.v_D_m_per_s = Eigen::MatrixXd::Zero(3, 3);
  track.buttons = {1, 2, 3};
  ReplayDevice replay(track);
  ASSERT_TRUE(replay.Open(nullptr));
  DeviceState s;
  replay.BeginTick(5.0);  // time zero of the recording: the first tick
  ASSERT_TRUE(replay.Read(&s));
  EXPECT_DOUBLE_EQ(s.p_D_m.x(), 0.0);
  replay.BeginTick(5.15);
  replay.Read(&s);
  EXPECT_NEAR(s.p_D_m.x(), 0.02, 1e-12);  // halfway between 0.01 and 0.03
  EXPECT_EQ(s.buttons, 2u);
  EXPECT_EQ(s.health, DeviceHealth::kOk);
  replay.BeginTick(5.3);
  replay.Read(&s);
  EXPECT_TRUE(replay.finished());
  EXPECT_DOUBLE_EQ(s.p_D_m.x(), 0.03);
  EXPECT_EQ(s.buttons, 0u);
  EXPECT_TRUE(s.v_D_m_per_s.isZero());

  ReplayOptions looping;
  looping.loop = true;
  ReplayDevice again(track, looping);
  again.Open(nullptr);
  again.BeginTick(0.0);
  again.BeginTick(0.25);  // 0.05 into the second round
  again.Read(&s);
  EXPECT_FALSE(again.finished());
  EXPECT_NEAR(s.p_D_m.x(), 0.005, 1e-12);
}

TEST(ReplayDevice, RecordThenReplayThenRecordGivesTheSameMovement) {
  TempFolder first("replay_first"), second("replay_second");
  SimulatedFalcon falcon(SimulatedFalconOptions{}, std::make_unique<ExpertHand>(
                                                       std::vector<core::ReferenceTrajectory>{testing::TestGesture()}));
  ASSERT_TRUE(falcon.Open(nullptr));
  const std::string recorded = RecordPress(falcon, first, true);
  const testing::RecordingFile a = testing::ReadRecording(recorded);
  ASSERT_TRUE(a.ok) << a.error;
  ASSERT_GT(a.rows.size(), 3000u);

  // the replay holds the button from its first sample to its last: the armed recorder takes
  // exactly the replayed movement
  auto replay = MakeDevice("replay:" + recorded, {});
  ASSERT_TRUE(replay->Open(nullptr));
  const testing::RecordingFile b = testing::ReadRecording(RecordPress(*replay, second, false));
  ASSERT_TRUE(b.ok) << b.error;
  ASSERT_NEAR(static_cast<double>(b.rows.size()), static_cast<double>(a.rows.size()), 1.0);
  const std::size_t n = std::min(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(b.rows[i][0], a.rows[i][0], 1e-9) << "row " << i;
    for (int c = 1; c <= 6; ++c) ASSERT_NEAR(b.rows[i][c], a.rows[i][c], 1e-9) << "row " << i << " column " << c;
  }
}

TEST(DeviceFactory, MakesTheScriptedExpertFromABundledGesture) {
  DeviceFactoryOptions options;
  options.assets_dir = HST_ASSETS_DIR;
  options.performances = 3;
  options.seed = 7;
  auto device = MakeDevice("sim:expert:pull-left-right-forward", options);
  auto* hand = dynamic_cast<ExpertHand*>(dynamic_cast<SimulatedFalcon*>(device.get())->hand());
  ASSERT_NE(hand, nullptr);
  EXPECT_EQ(hand->performances(), 3);

  // demo 0 is core::PlanPerformance with DemoSeed(seed, 0): the recorded movement follows it
  const core::Gesture gesture = core::LoadGesture(std::string(HST_ASSETS_DIR) + "/gestures/pull-left-right-forward.json");
  const core::GesturePath path = core::PlanPerformance(gesture, core::HumanVariability{}, core::DemoSeed(7, 0));
  TempFolder dir("factory_expert");
  ASSERT_TRUE(device->Open(nullptr));
  const testing::RecordingFile file = testing::ReadRecording(RecordPress(*device, dir, true));
  ASSERT_TRUE(file.ok) << file.error;
  // the button goes down press_lead_s before the performance starts and up release_lag_s after
  const ExpertHandOptions expert;
  EXPECT_NEAR(file.last_t(), path.duration_s + expert.press_lead_s + expert.release_lag_s, 0.01);
  double sum = 0.0;
  for (const auto& row : file.rows) {
    const Eigen::Vector3d p(row[1], row[2], row[3]);
    sum += (p - path.PositionAt(row[0] - expert.press_lead_s)).squaredNorm();
  }
  EXPECT_LT(std::sqrt(sum / static_cast<double>(file.rows.size())), 0.5e-3);
}

TEST(DeviceFactory, ExpertAndReplayStringsExplainWhatIsWrong) {
  DeviceFactoryOptions options;
  options.assets_dir = HST_ASSETS_DIR;
  auto error = [&](const std::string& spec) {
    try {
      MakeDevice(spec, options);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string gesture = error("sim:expert:juggle");
  EXPECT_NE(gesture.find("no gesture 'juggle'"), std::string::npos) << gesture;
  EXPECT_NE(gesture.find("lift-push-lower-return, pull-left-right-forward"), std::string::npos) << gesture;
  EXPECT_NE(error("sim:expert:").find("no gesture given"), std::string::npos);
  EXPECT_NE(error("replay:/nonexistent/demo.csv").find("/nonexistent/demo.csv"), std::string::npos);
  EXPECT_NE(error("replay:x.csv#zero").find("the demo after '#' must be a number"), std::string::npos);
  EXPECT_NE(error("replay:").find("no file given"), std::string::npos);
}

}  // namespace
}  // namespace hst::dev
