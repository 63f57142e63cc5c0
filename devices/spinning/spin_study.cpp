#include "devices/spinning/spin_study.h"

#include <algorithm>
#include <cmath>

#include "core/spin_random.h"

namespace hst::spin {
namespace {

// independent seeds for each series of the study
std::uint64_t SeriesSeed(std::uint64_t seed, std::uint64_t series) {
  core::SpinRandom r(seed ^ (0x9E3779B97F4A7C15ULL * (series + 1)));
  return r.NextSeed();
}

void Report(const StudyOptions& o, const std::string& stage, int done, int total) {
  if (o.progress) o.progress(stage, done, total);
}

}  // namespace

void AttachThesisNumbers(core::SpinSession* s) {
  // thesis Table 4.1
  for (core::SpinRow& row : s->spin_table) {
    if (row.method == "GMM/GMR") row.thesis_median_deg = 170, row.thesis_max_deg = 183, row.thesis_min_deg = 157;
    if (row.method == "GMM+DTW/GMR") row.thesis_median_deg = 206, row.thesis_max_deg = 221, row.thesis_min_deg = 196;
    if (row.method == "HMM/GMRa") row.thesis_median_deg = 235, row.thesis_max_deg = 256, row.thesis_min_deg = 216;
  }
  // thesis Tables 5.1 and 5.2
  struct Ref { double target, final_deg, time_s, error_deg; };
  static const Ref kCatch[] = {{90, 91.63, 2.007, 1.63}, {120, 119.4, 2.1739, 0.6}, {180, 182.1, 2.4612, 2.1}};
  static const Ref kGait[] = {{90, 91.03, 7.520, 1.03}, {120, 120.8, 10.608, 0.8}, {180, 180.4, 11.782, 0.4}};
  auto attach = [](std::vector<core::TargetRow>& rows, const Ref (&refs)[3]) {
    for (core::TargetRow& row : rows)
      for (const Ref& r : refs)
        if (std::abs(row.target_deg - r.target) < 1e-9) {
          row.thesis_final_deg = r.final_deg;
          row.thesis_time_s = r.time_s;
          row.thesis_error_deg = r.error_deg;
        }
  };
  attach(s->catch_table, kCatch);
  attach(s->gaiting_table, kGait);
}

void RecordSessionDemos(SpinModel& model, const StudyOptions& o, core::SpinSession* s) {
  Report(o, "demonstrations", 0, 1);
  const DemoRecording rec = RecordDemonstrations(model, o.params, o.demos, SeriesSeed(o.seed, 0));
  s->demos = rec.demos;
  s->demo_timelines = rec.timelines;
  s->demo_outcomes = rec.outcomes;
  Report(o, "demonstrations", 1, 1);
}

void LearnSessionProfiles(const StudyOptions& o, core::SpinSession* s) {
  core::SpinLearnOptions learn = o.learn;
  learn.seed = SeriesSeed(o.seed, 1);
  learn.progress = [&](const std::string& stage, int done, int total) { Report(o, stage, done, total); };
  core::SpinLearning l = core::LearnSpinProfiles(s->demos, learn);
  s->profiles = std::move(l.profiles);
  s->selection = std::move(l.selection);
  s->chosen_k = l.chosen;
  s->K = l.K;
  s->k_reason = l.k_reason;
}

void RunSpinTable(SpinModel& model, const StudyOptions& o, core::SpinSession* s) {
  std::vector<std::pair<std::string, SpinMotion>> motions;
  motions.emplace_back("expert", ExpertMotionPlan(model, o.params));
  for (const core::LearnedProfile& p : s->profiles) motions.emplace_back(p.method, SpinMotion{p.reference, false});
  s->spin_table.clear();
  const int total = static_cast<int>(motions.size()) * o.trials;
  int done = 0;
  for (size_t m = 0; m < motions.size(); ++m) {
    core::SpinRow row;
    row.method = motions[m].first;
    for (int i = 0; i < o.trials; ++i) {
      const std::uint64_t seed = SeriesSeed(o.seed, 100 + m * 1000 + i);
      TrialResult r = RunSpin(model, o.params, motions[m].second, seed, i == 0);
      row.total_deg.push_back(r.outcome.final_deg);
      if (i == 0) s->example_traces.emplace_back("spin " + row.method, std::move(r.trace));
      Report(o, "Table 4.1 (spin without catching)", ++done, total);
    }
    core::Summarize(&row);
    s->spin_table.push_back(std::move(row));
  }
  AttachThesisNumbers(s);
}

const core::LearnedProfile* FastestProfile(const core::SpinSession& s) {
  const core::LearnedProfile* best = nullptr;
  double best_median = -1e300;
  for (const core::LearnedProfile& p : s.profiles)
    for (const core::SpinRow& row : s.spin_table)
      if (row.method == p.method && row.median_deg > best_median) {
        best_median = row.median_deg;
        best = &p;
      }
  return best;
}

SpinMotion CatchMotion(const SpinModel& model, const core::SpinSession& s) {
  if (const core::LearnedProfile* best = FastestProfile(s)) return SpinMotion{best->reference, false};
  return ExpertMotionPlan(model, s.params);
}

void RunCatchTables(SpinModel& model, VisionBackend& vision, const StudyOptions& o, core::SpinSession* s) {
  const SpinMotion motion = CatchMotion(model, *s);
  const core::LearnedProfile* fastest = FastestProfile(*s);
  s->catch_profile = fastest ? fastest->method : "expert";

  // Fig. 5.2: learn T_a at phi_d = 90 deg
  s->ilc = LearnCatchDelay(model, o.params, motion, vision, SeriesSeed(o.seed, 2),
                           &s->learned_delay_s, [&](int k, int n) { Report(o, "ILC of T_a", k, n); });

  // Table 5.1 with the learned T_a, Table 5.2 by finger gaiting
  s->catch_table.clear();
  s->gaiting_table.clear();
  const int total = static_cast<int>(o.targets_deg.size()) * o.trials;
  int done_catch = 0, done_gait = 0;
  for (size_t t = 0; t < o.targets_deg.size(); ++t) {
    core::TargetRow row;
    row.target_deg = o.targets_deg[t];
    for (int i = 0; i < o.trials; ++i) {
      TrialResult r = RunCatch(model, o.params, motion, vision, row.target_deg, s->learned_delay_s,
                               SeriesSeed(o.seed, 3000 + t * 1000 + i), i == 0);
      row.trials.push_back(r.outcome);
      if (i == 0) s->example_traces.emplace_back("catch " + std::to_string(static_cast<int>(row.target_deg)), std::move(r.trace));
      Report(o, "Table 5.1 (catching)", ++done_catch, total);
    }
    core::Summarize(&row);
    s->catch_table.push_back(std::move(row));
  }
  for (size_t t = 0; t < o.targets_deg.size(); ++t) {
    core::TargetRow row;
    row.target_deg = o.targets_deg[t];
    for (int i = 0; i < o.trials; ++i) {
      TrialResult r = RunGaiting(model, o.params, vision, row.target_deg, SeriesSeed(o.seed, 6000 + t * 1000 + i), i == 0);
      row.trials.push_back(r.outcome);
      if (i == 0) s->example_traces.emplace_back("gaiting " + std::to_string(static_cast<int>(row.target_deg)), std::move(r.trace));
      Report(o, "Table 5.2 (finger gaiting)", ++done_gait, total);
    }
    core::Summarize(&row);
    s->gaiting_table.push_back(std::move(row));
  }
  AttachThesisNumbers(s);
}

void RunStudy(SpinModel& model, VisionBackend& vision, const StudyOptions& o, core::SpinSession* s) {
  s->params = o.params;
  s->seed = o.seed;
  s->vision_backend = vision.name();
  s->example_traces.clear();
  RecordSessionDemos(model, o, s);
  LearnSessionProfiles(o, s);
  RunSpinTable(model, o, s);
  RunCatchTables(model, vision, o, s);
}

}  // namespace hst::spin
