// The hand-spinning panel's logic with no renderer and no simulation: a fake SpinService records
// the jobs the panel asks for and hands back canned results, so the intents, the busy state and
// what the panel draws from results are checked in milliseconds.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/ui/null_host.h"
#include "ui/app_state.h"
#include "ui/spin_panel.h"

namespace hst::ui {
namespace {

using test::NullHost;

struct Submitted {
  SpinJob job;
  SpinSettings settings;
};

// a service whose jobs finish when the test says so
class FakeSpinService : public SpinService {
 public:
  void Submit(SpinJob job, const SpinSettings& settings) override { submitted.push_back({job, settings}); }
  void Update(SpinState* state) override {
    state->service_available = true;
    if (!finish) return;
    finish = false;
    state->running.reset();
    state->session = session;
    state->trial = trial;
    ++state->results;
  }
  std::vector<Submitted> submitted;
  bool finish = false;
  std::shared_ptr<const core::SpinSession> session;
  std::shared_ptr<const SpinTrial> trial;
};

AppState OnSpinScreen() {
  AppState s;
  s.screen = Screen::kHandSpin;
  return s;
}

// a smooth fake profile: 4 angles and 4 forces over 3 s, with a constant sd
std::shared_ptr<const core::SpinSession> CannedSession() {
  auto s = std::make_shared<core::SpinSession>();
  const int T = 300;
  Eigen::MatrixXd q(T, 4), f(T, 4);
  for (int i = 0; i < T; ++i)
    for (int c = 0; c < 4; ++c) {
      q(i, c) = 0.5 * std::sin(0.02 * i + c);
      f(i, c) = 10.0 * std::cos(0.02 * i + c);
    }
  core::LearnedProfile p;
  p.method = "HMM/GMRa";
  p.K = 5;
  p.reference = core::MakeReferenceProfile(0.0, 0.01, q, f, core::SpinTimeline{});
  p.q_sd_rad = Eigen::MatrixXd::Constant(T, 4, 0.05);
  p.f_sd_N = Eigen::MatrixXd::Constant(T, 4, 0.5);
  s->profiles.push_back(p);
  s->K = 5;
  s->k_reason = "K = 5 as given";
  return s;
}

TEST(SpinPanel, WithoutASimulationTheJobButtonsAreDisabledAndAJobIsRefusedWithAReason) {
  NullHost host(OnSpinScreen());
  EXPECT_TRUE(host.driver().Item("spin.fit").disabled);
  EXPECT_TRUE(host.driver().Item("spin.catch").disabled);
  AppState state;
  StartSpinJob(SpinJob::kFit, nullptr, &state);
  EXPECT_FALSE(state.spin.running);
  EXPECT_EQ(state.status.severity, Severity::kWarning);
  EXPECT_NE(state.status.text.find("not available"), std::string::npos);
}

TEST(SpinPanel, ButtonsBecomeJobsWithTheChosenSettingsAndOneJobRunsAtATime) {
  NullHost host(OnSpinScreen());
  FakeSpinService service;
  host.app().set_spin_service(&service);
  host.driver().Frames(2);
  EXPECT_FALSE(host.driver().Item("spin.fit").disabled);

  host.driver().Click("spin.method.0");
  EXPECT_EQ(host.state().spin.settings.method, 0);
  host.driver().Click("spin.fit");
  ASSERT_EQ(service.submitted.size(), 1u);
  EXPECT_EQ(service.submitted[0].job, SpinJob::kFit);
  EXPECT_EQ(service.submitted[0].settings.method, 0);
  EXPECT_EQ(host.state().spin.running, SpinJob::kFit);
  EXPECT_EQ(host.state().spin.tab, SpinTab::kProfiles);

  // busy: every job button is disabled until the service reports the end
  host.driver().Frames(2);
  EXPECT_TRUE(host.driver().Item("spin.catch").disabled);
  EXPECT_TRUE(host.driver().Item("spin.progress").visible);
  service.session = CannedSession();
  service.finish = true;
  host.driver().Frames(2);
  EXPECT_FALSE(host.state().spin.running);
  EXPECT_EQ(host.state().spin.results, 1);

  host.driver().Click("spin.catch");
  ASSERT_EQ(service.submitted.size(), 2u);
  EXPECT_EQ(service.submitted[1].job, SpinJob::kCatch);
  EXPECT_EQ(service.submitted[1].settings.target_deg, 120.0);
  EXPECT_EQ(host.state().spin.tab, SpinTab::kTrial);
}

TEST(SpinPanel, TheChosenProfileIsPlottedWithItsBandAndTabsFollowClicks) {
  NullHost host(OnSpinScreen());
  FakeSpinService service;
  host.app().set_spin_service(&service);
  service.session = CannedSession();
  service.finish = true;
  host.driver().Frames(3);
  // HMM/GMRa is the default learner: its four angles are drawn
  for (const char* c : {"q11", "q12", "q21", "q22"}) {
    const ExposedItem& series = host.driver().Item(std::string("spin.angles.series.") + c);
    EXPECT_TRUE(series.visible) << c;
  }
  EXPECT_TRUE(host.driver().Item("spin.forces.series.fn1").visible);
  // a learner that was not fitted: no profile lines
  host.driver().Click("spin.method.1");
  host.driver().Frames(2);
  EXPECT_EQ(host.app().registry()->Find("spin.angles.series.q11"), nullptr);

  host.driver().Click("spin.tab.results");
  host.driver().Frames(2);
  EXPECT_EQ(host.state().spin.tab, SpinTab::kResults);
  // no study yet: the tables say how to fill them instead
  EXPECT_EQ(host.app().registry()->Find("spin.table.4_1"), nullptr);
}

TEST(SpinPanel, SettingsAreClampedToWhatTheSimulationAccepts) {
  SpinState s;
  SpinIntents in;
  in.K = 99;
  in.target_deg = 1000;
  in.method = 7;
  in.demos = 0;
  ApplySpinIntents(in, &s);
  EXPECT_EQ(s.settings.K, 30);
  EXPECT_EQ(s.settings.target_deg, 300.0);
  EXPECT_EQ(s.settings.method, kSpinMethodCount - 1);
  EXPECT_EQ(s.settings.demos, 1);
}

}  // namespace
}  // namespace hst::ui
