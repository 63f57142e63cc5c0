// Recorder in virtual time (the caller pumps): columns, the commanded force, start/stop by API and
// by the grip button, atomic publication, overflow and bad folders.
#include "devices/recorder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "core/error.h"
#include "devices/expert_hand.h"
#include "devices/servo_loop.h"
#include "devices/simulated_falcon.h"
#include "tests/devices/operator_test_support.h"
#include "tests/devices/recording_test_support.h"

namespace hst::dev {
namespace {

using testing::ReadRecording;
using testing::RecordingFile;
using testing::TempFolder;

RecorderOptions Pumped() {
  RecorderOptions o;
  o.writer_thread = false;
  return o;
}

class Push : public ForceEffect {
 public:
  Eigen::Vector3d Force(double t_s, const DeviceState&) override { return {std::sin(t_s), 0.5, -10.0}; }
};

TEST(Recorder, WritesEveryTickWithTheForceAfterTheSafetyFilter) {
  TempFolder dir("recorder_api");
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  Recorder recorder(Pumped());
  ServoLoop loop(falcon);
  Push push;
  loop.AddEffect(&push);
  loop.AttachRecorder(&recorder);
  loop.StepFor(0.1);
  recorder.StartFile(dir / "trial.csv");
  std::vector<ServoSnapshot> snapshots;
  for (int k = 0; k < 700; ++k) {
    loop.Step(0.001);
    loop.DrainSnapshots(&snapshots);
    if (k % 100 == 0) recorder.Pump();
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "trial.csv.partial"));
  EXPECT_FALSE(std::filesystem::exists(dir / "trial.csv"));
  recorder.Stop();
  loop.Step(0.001);
  recorder.Pump();
  EXPECT_FALSE(std::filesystem::exists(dir / "trial.csv.partial"));
  const RecordingFile file = ReadRecording(dir / "trial.csv");
  ASSERT_TRUE(file.ok) << file.error;
  EXPECT_EQ(file.header, "t,x,y,z,vx,vy,vz,fx,fy,fz,buttons");
  ASSERT_EQ(file.rows.size(), 700u);
  EXPECT_EQ(recorder.counters().files_completed, 1);
  EXPECT_EQ(recorder.counters().samples_written, 700u);
  EXPECT_EQ(recorder.last_file(), dir / "trial.csv");
  // the tick after StartFile is t = 0: the last 700 snapshots are the recorded ticks
  const std::size_t first = snapshots.size() - 700;
  for (std::size_t i = 0; i < file.rows.size(); ++i) {
    const auto& row = file.rows[i];
    const ServoSnapshot& s = snapshots[first + i];
    ASSERT_NEAR(row[0], 0.001 * static_cast<double>(i), 1e-9);
    for (int a = 0; a < 3; ++a) {
      ASSERT_NEAR(row[1 + a], s.device.p_D_m[a], 1e-7);
      ASSERT_NEAR(row[4 + a], s.device.v_D_m_per_s[a], 1e-6);
      ASSERT_NEAR(row[7 + a], s.f_cmd_D_N[a], 1e-5);  // after the filter: |f| <= ramp x 4 N
    }
    ASSERT_LE(std::hypot(row[7], row[8], row[9]), 4.0 + 1e-4);
  }
}

TEST(Recorder, EveryPressOfTheRecordButtonIsOneDemonstration) {
  TempFolder dir("recorder_button");
  std::vector<core::ReferenceTrajectory> performances = {testing::TestGesture(2.0), testing::TestGesture(2.5)};
  SimulatedFalcon falcon(SimulatedFalconOptions{}, std::make_unique<ExpertHand>(performances));
  ASSERT_TRUE(falcon.Open(nullptr));
  Recorder recorder(Pumped());
  ServoLoop loop(falcon);
  loop.AttachRecorder(&recorder);
  recorder.ArmButton(dir.path().string(), 1);
  for (int i = 0; i < 2; ++i) {
    const testing::Trace trace = testing::PerformedTrial(loop, i);
    recorder.Pump();
    const RecordingFile file = ReadRecording(dir / ("demo_0" + std::to_string(i + 1) + ".csv"));
    ASSERT_TRUE(file.ok) << file.error;
    EXPECT_EQ(file.rows.size(), trace.t_s.size());
    for (const auto& row : file.rows) EXPECT_EQ(row[10], 4.0);  // the centre button, held
  }
  EXPECT_EQ(recorder.counters().files_completed, 2);
}

TEST(Recorder, StartingAnotherFileFinishesTheFirst) {
  TempFolder dir("recorder_switch");
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  Recorder recorder(Pumped());
  ServoLoop loop(falcon);
  loop.AttachRecorder(&recorder);
  recorder.StartFile(dir / "a.csv");
  loop.StepFor(0.2);
  recorder.StartFile(dir / "b.csv");
  loop.StepFor(0.3);
  recorder.Stop();
  loop.Step(0.001);
  recorder.Pump();
  EXPECT_EQ(ReadRecording(dir / "a.csv").rows.size(), 200u);
  EXPECT_EQ(ReadRecording(dir / "b.csv").rows.size(), 300u);
}

TEST(Recorder, AFullRingDropsSamplesInsteadOfBlockingTheLoop) {
  TempFolder dir("recorder_full");
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  RecorderOptions o = Pumped();
  o.ring_capacity = 64;
  Recorder recorder(o);
  ServoLoop loop(falcon);
  loop.AttachRecorder(&recorder);
  recorder.StartFile(dir / "full.csv");
  loop.StepFor(0.5);  // nobody pumps
  recorder.Stop();
  loop.Step(0.001);
  recorder.Pump();
  const RecordingFile file = ReadRecording(dir / "full.csv");
  ASSERT_TRUE(file.ok) << file.error;
  EXPECT_GT(recorder.counters().samples_dropped, 400u);
  EXPECT_EQ(file.rows.size() + recorder.counters().samples_dropped, 500u);
}

TEST(Recorder, RefusesAFolderThatDoesNotExist) {
  Recorder recorder(Pumped());
  try {
    recorder.StartFile("/nonexistent/hst/trial.csv");
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_THROW(recorder.ArmButton("/nonexistent/hst"), core::InputError);
}

}  // namespace
}  // namespace hst::dev
