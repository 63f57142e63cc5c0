// The hand-spinning service runs MuJoCo jobs on its own worker thread while the UI thread polls it
// every frame: these tests drive exactly that exchange (one thread submits and polls Update, the
// worker records, fits and spins), so the tsan preset checks the service's locking with real
// simulation work behind it.
#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <string>
#include <thread>

#include "app/spin_service.h"

namespace hst::app {
namespace {

// what the UI thread does every frame, until the job's results arrive
ui::SpinState PollUntilDone(SimulatedSpinService& service, std::set<std::string>* stages) {
  ui::SpinState state;
  const long before = state.results;
  while (state.results == before) {
    service.Update(&state);
    if (!state.stage.empty() && stages != nullptr) stages->insert(state.stage);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return state;
}

ui::SpinSettings SmallSettings() {
  ui::SpinSettings s;
  s.demos = 2;
  s.K = 4;  // fixed: no criterion sweep, keeps the job short under the sanitizer
  s.seed = 7;
  return s;
}

TEST(SpinServiceThreads, ARunJobRecordsFitsAndSpinsOffTheUiThreadWhileItIsPolled) {
  SimulatedSpinService service;
  ui::SpinState probe;
  service.Update(&probe);
  ASSERT_TRUE(probe.service_available) << probe.error;

  service.Submit(ui::SpinJob::kRun, SmallSettings());
  std::set<std::string> stages;
  const ui::SpinState state = PollUntilDone(service, &stages);

  EXPECT_TRUE(state.error.empty()) << state.error;
  EXPECT_FALSE(service.busy());
  ASSERT_NE(state.session, nullptr);
  EXPECT_EQ(state.session->demos.demo_count(), 2);
  EXPECT_FALSE(state.session->profiles.empty());
  ASSERT_NE(state.trial, nullptr);
  EXPECT_GT(state.trial->trace.samples(), 100);
  EXPECT_GT(state.trial->outcome.final_deg, 10.0) << "the disk did not turn";
  EXPECT_FALSE(stages.empty()) << "the worker's progress never reached the polling thread";
}

TEST(SpinServiceThreads, ASecondJobWhileOneRunsIsIgnoredAndTheFirstStillFinishes) {
  SimulatedSpinService service;
  service.Submit(ui::SpinJob::kRecordDemos, SmallSettings());
  service.Submit(ui::SpinJob::kStudy, SmallSettings());  // busy: ignored
  const ui::SpinState state = PollUntilDone(service, nullptr);
  EXPECT_TRUE(state.error.empty()) << state.error;
  ASSERT_NE(state.session, nullptr);
  EXPECT_EQ(state.session->demos.demo_count(), 2);
  EXPECT_TRUE(state.session->profiles.empty()) << "the ignored study ran anyway";
}

TEST(SpinServiceThreads, DestroyingTheServiceMidJobCancelsAndJoinsTheWorker) {
  auto service = std::make_unique<SimulatedSpinService>();
  ui::SpinSettings settings = SmallSettings();
  settings.trials = 50;
  service->Submit(ui::SpinJob::kStudy, settings);
  // wait until the worker is inside the job, then tear down as closing the app does
  ui::SpinState state;
  while (state.stage.empty() || state.stage == "starting") {
    service->Update(&state);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(service->busy());
  service.reset();  // must return (ctest's timeout catches a hang) with no race on the way
}

}  // namespace
}  // namespace hst::app
