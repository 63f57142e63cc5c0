// Nothing in a servo tick allocates: every global operator new is counted while Step runs, over
// ticks that exercise guidance with assist-as-needed, the simulated Falcon with a learning novice,
// faults, commands, the recorder tap and the snapshot exchange.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "devices/novice_hand.h"
#include "devices/recorder.h"
#include "devices/servo_loop.h"
#include "devices/simulated_falcon.h"
#include "tests/devices/operator_test_support.h"
#include "tests/devices/recording_test_support.h"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

// replace the global allocation functions of this test program: count, then allocate. (GCC
// cannot see that this operator delete pairs with this operator new and warns wrongly.)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace hst::dev {
namespace {

// Step with the counter armed
void CountedSteps(ServoLoop& loop, int ticks) {
  counting = true;
  for (int i = 0; i < ticks; ++i) loop.Step(0.001);
  counting = false;
}

TEST(ServoTick, AllocatesNothing) {
  testing::TempFolder dir("no_allocation");
  NoviceProfile profile;
  ASSERT_TRUE(NoviceProfileByName("average", &profile));
  SimulatedFalconOptions o;
  o.faults.jitter_s = 0.001;
  o.faults.drop_probability = 0.01;
  SimulatedFalcon falcon(o, std::make_unique<NoviceHand>(profile, 5));
  ASSERT_TRUE(falcon.Open(nullptr));
  RecorderOptions ro;
  ro.writer_thread = false;
  Recorder recorder(ro);
  ServoLoop loop(falcon);
  loop.AttachRecorder(&recorder);
  ASSERT_TRUE(loop.SetTrajectory(testing::TestGesture()));
  recorder.StartFile(dir / "trial.csv");
  core::GuidanceOptions guidance;
  guidance.assist.enabled = true;

  allocations = 0;
  for (int trial = 0; trial < 3; ++trial) {
    loop.Send(ServoCommand::StartGuidance(guidance));  // the application side may allocate
    CountedSteps(loop, 6000);                           // guided: the novice senses and learns
    recorder.Pump();
  }
  OperatorCommand perform;
  perform.type = OperatorCommandType::kPerform;
  loop.Send(ServoCommand::Operator(perform));
  CountedSteps(loop, 6000);                              // unguided attempt
  loop.Send(ServoCommand::Setpoint(Eigen::Vector3d(0.01, 0, 0), 400.0));
  CountedSteps(loop, 300);                               // the set-point goes stale: a fault
  loop.Send(ServoCommand::Of(ServoCommandType::kClearFault));
  CountedSteps(loop, 100);
  recorder.Stop();
  CountedSteps(loop, 10);
  recorder.Pump();

  ServoSnapshot s;
  loop.Latest(&s);
  EXPECT_EQ(s.safety.fault, ServoFault::kNone);
  EXPECT_EQ(static_cast<NoviceHand*>(falcon.hand())->practice_trials(), 3);
  EXPECT_EQ(recorder.counters().files_completed, 1);
  EXPECT_EQ(allocations.load(), 0) << "allocations inside servo ticks";
}

}  // namespace
}  // namespace hst::dev
