// The recorder with its writer thread next to a real-time servo loop, and crash safety: a
// recording process killed with SIGKILL leaves a readable file missing at most 100 ms.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <random>
#include <thread>
#include <vector>

#include "devices/recorder.h"
#include "devices/servo_loop.h"
#include "devices/simulated_falcon.h"
#include "tests/devices/recording_test_support.h"

namespace hst::dev {
namespace {

using testing::ReadRecording;
using testing::RecordingFile;
using testing::TempFolder;

std::int64_t MonotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

ServoConfig Lenient() {
  ServoConfig c;
  c.safety.max_lateness_s = 0.5;  // recording does not care about forces; keep faults out of it
  return c;
}

TEST(RecorderThreads, StreamsARealTimeRunToAFile) {
  TempFolder dir("recorder_rt");
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  Recorder recorder;  // with its writer thread
  ServoLoop loop(falcon, Lenient());
  loop.AttachRecorder(&recorder);
  std::string error;
  ASSERT_TRUE(loop.Start(&error)) << error;
  recorder.StartFile(dir / "run.csv");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  recorder.Stop();
  for (int i = 0; i < 200 && recorder.counters().files_completed == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  loop.Stop();
  ASSERT_EQ(recorder.counters().files_completed, 1) << recorder.TakeError();
  const RecordingFile file = ReadRecording(dir / "run.csv");
  ASSERT_TRUE(file.ok) << file.error;
  EXPECT_GT(file.rows.size(), 300u);
  EXPECT_LT(file.rows.size(), 700u);
  for (std::size_t i = 1; i < file.rows.size(); ++i) ASSERT_GT(file.rows[i][0], file.rows[i - 1][0]);
  EXPECT_EQ(recorder.counters().samples_dropped, 0u);
}

// the child: a real-time loop recording until it is killed; it tells the parent (through the
// pipe) the CLOCK_MONOTONIC time of the recording's t = 0
[[noreturn]] void RecordUntilKilled(const std::string& path, int pipe_fd) {
  SimulatedFalconOptions o;
  SimulatedFalcon falcon(o);
  falcon.Open(nullptr);
  Recorder recorder;
  ServoLoop loop(falcon, Lenient());
  loop.AttachRecorder(&recorder);
  std::string error;
  if (!loop.Start(&error)) _exit(2);
  recorder.StartFile(path);
  // the first snapshot that is recording is the row with t = 0
  std::vector<ServoSnapshot> snapshots;
  double t0 = -1.0;
  for (int i = 0; i < 1000 && t0 < 0; ++i) {
    loop.DrainSnapshots(&snapshots);
    for (const ServoSnapshot& s : snapshots) {
      if (s.recording) {
        t0 = s.t_s;
        break;
      }
    }
    snapshots.clear();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (t0 < 0) _exit(3);
  const std::int64_t t0_ns = loop.start_time_ns() + static_cast<std::int64_t>(t0 * 1e9);
  if (write(pipe_fd, &t0_ns, sizeof(t0_ns)) != static_cast<ssize_t>(sizeof(t0_ns))) _exit(4);
  // keep recording; the parent kills us (and a stray child ends itself after 20 s)
  for (int i = 0; i < 2000; ++i) {
    loop.DrainSnapshots(&snapshots);
    snapshots.clear();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  _exit(5);
}

TEST(RecorderThreads, AKilledRecordingLeavesAReadableFileMissingAtMost100ms) {
  TempFolder dir("recorder_crash");
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> kill_after_ms(300, 900);
  for (int run = 0; run < 3; ++run) {
    const std::string path = dir / ("crash_" + std::to_string(run) + ".csv");
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      close(fds[0]);
      RecordUntilKilled(path, fds[1]);
    }
    close(fds[1]);
    std::int64_t t0_ns = 0;
    ASSERT_EQ(read(fds[0], &t0_ns, sizeof(t0_ns)), static_cast<ssize_t>(sizeof(t0_ns)));
    close(fds[0]);
    std::this_thread::sleep_for(std::chrono::milliseconds(kill_after_ms(rng)));
    const std::int64_t kill_ns = MonotonicNs();
    ASSERT_EQ(kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the child ended by itself: " << status;

    // never published (it was killed), but the partial file is a readable recording
    EXPECT_FALSE(std::filesystem::exists(path));
    const RecordingFile file = ReadRecording(path + ".partial");
    ASSERT_TRUE(file.ok) << file.error;
    EXPECT_EQ(file.header, "t,x,y,z,vx,vy,vz,fx,fy,fz,buttons");
    ASSERT_FALSE(file.rows.empty());
    const double recorded_s = static_cast<double>(kill_ns - t0_ns) * 1e-9;
    const double lost_s = recorded_s - file.last_t();
    std::printf("run %d: killed %.3f s into the recording, last row at %.3f s: lost %.1f ms\n", run, recorded_s,
                file.last_t(), 1e3 * lost_s);
    EXPECT_GE(lost_s, 0.0);
    EXPECT_LE(lost_s, 0.100);
  }
}

}  // namespace
}  // namespace hst::dev
