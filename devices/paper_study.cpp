#include "devices/paper_study.h"

#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/em.h"
#include "core/error.h"
#include "core/model_selection.h"
#include "core/pid.h"
#include "core/preprocess.h"
#include "core/scoring.h"
#include "core/skill_lookup.h"
#include "core/trainee_history.h"
#include "core/trainee_store.h"
#include "devices/device_factory.h"
#include "devices/novice_hand.h"
#include "devices/servo_loop.h"
#include "devices/session_runner.h"

namespace hst::dev {

namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

std::unique_ptr<HapticDevice> OpenDevice(const std::string& spec, const PaperStudyOptions& o, int performances = 10) {
  DeviceFactoryOptions f;
  f.assets_dir = o.assets_dir;
  f.seed = o.seed;
  f.performances = performances;
  std::unique_ptr<HapticDevice> device = MakeDevice(spec, f);
  std::string error;
  if (!device->Open(&error)) throw std::runtime_error("cannot open " + spec + ": " + error);
  return device;
}

// demonstration `index` by the scripted expert: the grip's path while it holds the centre
// button, at 100 Hz (what the bundled skills hold)
core::Demonstration RecordPerformance(ServoLoop& loop, int index) {
  OperatorCommand perform;
  perform.type = OperatorCommandType::kPerform;
  perform.index = index;
  loop.Send(ServoCommand::Operator(perform));
  std::vector<ServoSnapshot> snaps;
  std::vector<Eigen::Vector4d> rows;
  bool began = false, ended = false;
  for (int k = 0; k < 120000 && !ended; k += 10) {
    for (int i = 0; i < 10; ++i) loop.Step(0.001);
    snaps.clear();
    loop.DrainSnapshots(&snaps);
    for (const ServoSnapshot& s : snaps) {
      const bool down = (s.device.buttons & 0x4) != 0;
      if (down && (rows.empty() || s.t_s - rows.back()[0] >= 0.01 - 1e-9))
        rows.emplace_back(s.t_s, s.device.p_D_m.x(), s.device.p_D_m.y(), s.device.p_D_m.z());
      if (down) began = true;
      if (began && !down) ended = true;
    }
  }
  if (rows.size() < 10) throw std::runtime_error("the scripted expert did not perform demonstration " + std::to_string(index + 1));
  loop.StepFor(0.3);
  core::Demonstration d;
  d.input.resize(static_cast<Eigen::Index>(rows.size()));
  d.values.resize(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    d.input[static_cast<Eigen::Index>(i)] = rows[i][0] - rows.front()[0];
    d.values.row(static_cast<Eigen::Index>(i)) = rows[i].tail<3>().transpose();
  }
  return d;
}

core::DemoSet RecordDemos(const std::string& gesture, const PaperStudyOptions& o, double* mean_duration_s) {
  std::unique_ptr<HapticDevice> device = OpenDevice("sim:expert:" + gesture, o, o.demos);
  ServoLoop loop(*device);
  core::DemoSet set;
  set.input_name = "t";
  set.channels = {"x", "y", "z"};
  double sum = 0.0;
  for (int m = 0; m < o.demos; ++m) {
    set.demos.push_back(RecordPerformance(loop, m));
    sum += set.demos.back().input(set.demos.back().samples() - 1);
  }
  device->Close();
  *mean_duration_s = sum / o.demos;
  return set;
}

void SelectionTables(const core::DemoSet& demos, const PaperStudyOptions& o, GestureStudy* g) {
  const core::DemoSet pre = core::Preprocess(demos, core::PaperSkillTraining().preprocessing);
  const Eigen::MatrixXd data = pre.Stacked();
  const int n = static_cast<int>(data.rows()), dim = static_cast<int>(data.cols());
  std::vector<double> bics;
  for (int r = 0; r < o.runs; ++r) {
    const auto start = Clock::now();
    core::SelectionOptions s;
    s.method = core::SelectionMethod::kDirection;
    s.all_strategies = false;
    s.em.seed = static_cast<std::uint64_t>(r);
    const core::SelectionResult sel = core::SelectComponentCount(pre, s);
    core::EmOptions em = s.em;
    em.components = sel.K;
    const core::EmResult fit = core::FitGaussianMixture(data, em);
    const double bic = core::ComputeCriteria(fit.loglik, sel.K, dim, n, 0.01).bic;
    g->runs.push_back({r + 1, "direction", sel.K, Since(start), bic});
    bics.push_back(bic);
  }
  g->bic_threshold = Mean(bics);
  for (int r = 0; r < o.runs; ++r) {
    const auto start = Clock::now();
    core::SelectionOptions s;
    s.method = core::SelectionMethod::kIncremental;
    s.all_strategies = false;
    s.bic_threshold = g->bic_threshold;
    s.em.seed = static_cast<std::uint64_t>(r);
    const core::SelectionResult sel = core::SelectComponentCount(pre, s);
    double bic = 0.0;
    for (const core::IncrementalStep& step : sel.incremental.steps)
      if (step.K == sel.K) bic = step.bic;
    g->runs.push_back({r + 1, "incremental", sel.K, Since(start), bic});
  }
}

NoviceResult TrainNovice(core::TraineeStore& store, const GestureStudy& g, int novice, const NoviceProfile& profile,
                         core::SessionCondition condition, const PaperStudyOptions& o) {
  NoviceResult result;
  result.novice = novice;
  result.profile = profile.name;
  result.condition = condition;
  // the same seed in both conditions: the same simulated person, once with eyes open, once closed
  const std::string spec = "sim:novice:" + profile.name + ":" + std::to_string(o.seed + 100 * novice);
  std::unique_ptr<HapticDevice> device = OpenDevice(spec, o);
  SessionRunnerOptions ro;
  ro.countdown_s = o.countdown_s;
  SessionRunner runner(*device, g.model, ro);
  runner.SetCondition(condition);

  const TrialRun before = runner.RunPlayback(0);
  if (!before.ok) throw std::runtime_error(spec + ": attempt before practice: " + before.error);
  result.before_practice = before.score.loglik_mean;

  const std::string trainee = "novice-" + std::to_string(novice) + "-" + profile.name;
  for (const core::SessionPhase phase : {core::SessionPhase::kTraining, core::SessionPhase::kPlayback}) {
    core::SessionPlan plan;
    plan.skill = g.gesture;
    plan.condition = condition;
    plan.phase = phase;
    plan.trials = phase == core::SessionPhase::kTraining ? o.training_trials : o.playback_trials;
    plan.device = spec;
    core::SessionRecord session = store.CreateSession(trainee, plan, g.model);
    const std::string error = RunStoredSession(store, &session, runner);
    if (!error.empty()) throw std::runtime_error(spec + ": " + error);
    for (const core::TrialRecord& t : session.trials) {
      (phase == core::SessionPhase::kTraining ? result.training : result.playback).push_back(t.score.loglik_mean);
      if (phase == core::SessionPhase::kPlayback) result.playback_rmse_m += t.score.rmse / plan.trials;
    }
  }
  result.training_mean = Mean(result.training);
  result.playback_mean = Mean(result.playback);
  device->Close();
  return result;
}

}  // namespace

PaperStudy RunPaperStudy(const PaperStudyOptions& o) {
  const auto start = Clock::now();
  auto say = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };
  PaperStudy study;
  core::TraineeStore store(o.workspace);
  for (std::size_t gi = 0; gi < o.gestures.size(); ++gi) {
    GestureStudy g;
    g.gesture = o.gestures[gi];
    const std::string label = "gesture " + std::to_string(gi + 1) + " (" + g.gesture + ")";
    say(label + ": the scripted expert records " + std::to_string(o.demos) + " demonstrations");
    const core::DemoSet demos = RecordDemos(g.gesture, o, &g.recording_seconds);

    say(label + ": direction-change estimate vs incremental k-means, " + std::to_string(o.runs) + " runs each");
    SelectionTables(demos, o, &g);
    core::SkillTrainingOptions training = core::PaperSkillTraining();
    training.components = g.runs.front().K;  // the paper models with its own estimate
    g.model = core::TrainSkill(demos, training).model;

    const int reps = 200;
    const auto t0 = Clock::now();
    volatile double sink = 0.0;  // keeps the reproductions from being optimised away
    for (int i = 0; i < reps; ++i) sink = sink + core::ReproduceMean(g.model, 40)(0, 1);
    g.reproduction_ms = 1e3 * Since(t0) / reps;

    say(label + ": the Falcon alone along the reproduction (PID only)");
    for (const bool paper_gains : {false, true}) {
      std::unique_ptr<HapticDevice> falcon = OpenDevice("sim", o);
      SessionRunnerOptions ro;
      ro.countdown_s = 0.5;
      SessionRunner runner(*falcon, g.model, ro);
      core::GuidanceOptions guidance;
      guidance.gains = paper_gains ? core::PaperPidGains() : core::DefaultGuidancePidGains();
      const TrialRun run = runner.RunTraining(guidance);
      if (!run.ok) throw std::runtime_error("the Falcon alone: " + run.error);
      (paper_gains ? g.falcon_paper_gains_loglik_mean : g.falcon_loglik_mean) = run.score.loglik_mean;
      if (!paper_gains) {
        g.falcon_rms_error_m = run.guidance_error_m.value_or(0.0);
        g.falcon_reference = runner.reference();
        g.falcon_trajectory = run.trajectory;
      }
      falcon->Close();
    }

    const std::vector<NoviceProfile>& profiles = NoviceProfiles();
    std::vector<double> open_t, closed_t, open_p, closed_p, before;
    for (std::size_t n = 0; n < profiles.size(); ++n) {
      say(label + ": novice " + std::to_string(n + 1) + " of " + std::to_string(profiles.size()) + " (" + profiles[n].name +
          "), eyes open and eyes closed");
      for (const auto condition : {core::SessionCondition::kEyesOpen, core::SessionCondition::kEyesClosed}) {
        NoviceResult r = TrainNovice(store, g, static_cast<int>(n + 1), profiles[n], condition, o);
        const bool open = condition == core::SessionCondition::kEyesOpen;
        (open ? open_t : closed_t).push_back(r.training_mean);
        (open ? open_p : closed_p).push_back(r.playback_mean);
        before.push_back(r.before_practice);
        g.novices.push_back(std::move(r));
      }
    }
    g.training_open = Mean(open_t);
    g.training_closed = Mean(closed_t);
    g.playback_open = Mean(open_p);
    g.playback_closed = Mean(closed_p);
    g.training_difference = core::RelativeDifference(g.training_open, g.training_closed);
    g.playback_difference = core::RelativeDifference(g.playback_open, g.playback_closed);
    g.before_practice_mean = Mean(before);
    study.gestures.push_back(std::move(g));
  }
  study.seconds = Since(start);
  return study;
}

}  // namespace hst::dev
