// The servo loop on its own thread in real time: rate, commands across threads, a stall inside a
// tick, the fallback when real-time scheduling is refused, and zero force on stop.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "devices/mouse_hand.h"
#include "devices/servo_loop.h"
#include "devices/simulated_falcon.h"

namespace hst::dev {
namespace {

class Push : public ForceEffect {
 public:
  Eigen::Vector3d Force(double, const DeviceState&) override { return {0.0, 0.0, 1.0}; }
};

ServoConfig RealtimeConfig() {
  ServoConfig c;
  c.walls = false;
  // a loaded CI machine (and sanitizers) may be late now and then; these tests are about
  // mechanics, the stall test below about the 5 ms rule
  c.safety.max_lateness_s = 0.05;
  return c;
}

TEST(ServoLoopRealtime, TicksAtAboutOneKilohertzAndStopsWithZeroForce) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, RealtimeConfig());
  Push push;
  loop.AddEffect(&push);
  std::string error, warning;
  ASSERT_TRUE(loop.Start(&error, &warning)) << error;
  EXPECT_TRUE(loop.running());
  std::vector<ServoSnapshot> snapshots;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1000);
  while (std::chrono::steady_clock::now() < until) {
    loop.DrainSnapshots(&snapshots);
    std::this_thread::sleep_for(std::chrono::milliseconds(16));  // a 60 Hz UI
  }
  loop.Stop();
  loop.DrainSnapshots(&snapshots);
  EXPECT_FALSE(loop.running());
  ASSERT_GT(snapshots.size(), 500u);
  EXPECT_LT(snapshots.size(), 1100u);
  for (std::size_t i = 1; i < snapshots.size(); ++i) {
    ASSERT_GT(snapshots[i].t_s, snapshots[i - 1].t_s);
    ASSERT_EQ(snapshots[i].tick, snapshots[i - 1].tick + 1);
  }
  EXPECT_GT(snapshots.back().f_cmd_D_N.z(), 0.5);
  EXPECT_EQ(falcon.motor_force_D_N(), Eigen::Vector3d::Zero());  // written on the way out
  EXPECT_GT(loop.start_time_ns(), 0);
}

TEST(ServoLoopRealtime, CommandsFromTheUiThreadReachTheHand) {
  SimulatedFalcon falcon(SimulatedFalconOptions{}, std::make_unique<MouseHand>());
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoLoop loop(falcon, RealtimeConfig());
  std::string error;
  ASSERT_TRUE(loop.Start(&error)) << error;
  const Eigen::Vector3d target(0.02, 0.01, -0.01);
  ServoSnapshot s;
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(loop.Send(ServoCommand::HandTarget(target * std::min(1.0, i / 50.0))));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  loop.Latest(&s);
  loop.Stop();
  EXPECT_LT((s.device.p_D_m - target).norm(), 1e-3);
}

TEST(ServoLoopRealtime, AStallInsideATickZeroesThatTicksForce) {
  SimulatedFalconOptions o;
  o.faults.stall_at_s = 0.3;
  o.faults.stall_s = 0.02;  // the device read blocks for 20 ms once
  SimulatedFalcon falcon(o);
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoConfig c = RealtimeConfig();
  c.safety.max_lateness_s = 0.005;
  ServoLoop loop(falcon, c);
  Push push;
  loop.AddEffect(&push);
  std::string error;
  ASSERT_TRUE(loop.Start(&error)) << error;
  std::vector<ServoSnapshot> snapshots;
  for (int i = 0; i < 60; ++i) {
    // a loaded machine may already have faulted on a late tick before the stall: clear it
    if (i == 20) loop.Send(ServoCommand::Of(ServoCommandType::kClearFault));
    loop.DrainSnapshots(&snapshots);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  loop.Stop();
  loop.DrainSnapshots(&snapshots);
  // the stalled tick: it started at >= 0.3 s and the next one started 20 ms later
  std::size_t stalled = snapshots.size();
  for (std::size_t i = 0; i + 1 < snapshots.size(); ++i) {
    if (snapshots[i].t_s >= 0.299 && snapshots[i + 1].t_s - snapshots[i].t_s > 0.018) {
      stalled = i;
      break;
    }
  }
  ASSERT_LT(stalled, snapshots.size());
  ASSERT_GT(stalled, 0u);
  EXPECT_EQ(snapshots[stalled].f_cmd_D_N, Eigen::Vector3d::Zero());  // the stalled tick itself
  EXPECT_NE(snapshots[stalled].safety.fault, ServoFault::kNone);
  if (snapshots[stalled - 1].safety.fault == ServoFault::kNone) {
    EXPECT_GT(snapshots[stalled - 1].f_cmd_D_N.norm(), 0.0);
    EXPECT_EQ(snapshots[stalled].safety.fault, ServoFault::kMissedDeadline);
  }
  for (std::size_t i = stalled; i < snapshots.size(); ++i) {
    ASSERT_EQ(snapshots[i].f_cmd_D_N, Eigen::Vector3d::Zero());
  }
}

TEST(ServoLoopRealtime, RefusedRealtimeSchedulingFallsBackWithAWarning) {
  SimulatedFalcon falcon;
  ASSERT_TRUE(falcon.Open(nullptr));
  ServoConfig c = RealtimeConfig();
  c.realtime_priority = 1000;  // no system grants this: the request fails, the loop runs anyway
  ServoLoop loop(falcon, c);
  std::string error, warning;
  ASSERT_TRUE(loop.Start(&error, &warning)) << error;
  EXPECT_FALSE(loop.realtime_scheduling());
  EXPECT_NE(warning.find("real-time scheduling refused"), std::string::npos) << warning;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ServoSnapshot s;
  EXPECT_TRUE(loop.Latest(&s));
  EXPECT_GT(s.tick, 20u);
  loop.Stop();
}

}  // namespace
}  // namespace hst::dev
