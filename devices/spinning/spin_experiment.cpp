#include "devices/spinning/spin_experiment.h"

#include <cmath>

#include "core/finger_gaiting.h"
#include "core/scripted_expert.h"
#include "core/spin_profiles.h"
#include "core/spin_random.h"

namespace hst::spin {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// seeds for trial i of a series, independent of each other
std::uint64_t TrialSeed(std::uint64_t seed, int i) {
  core::SpinRandom r(seed * 1000003ULL + static_cast<std::uint64_t>(i));
  return r.NextSeed();
}

}  // namespace

DemoRecording RecordDemonstrations(SpinModel& model, const core::SpinParams& params, int M,
                                   std::uint64_t seed) {
  DemoRecording rec;
  rec.demos.channels = core::SpinChannels();
  core::SpinRandom styles(seed);
  for (int m = 0; m < M; ++m) {
    const core::ExpertStyle style = core::DrawExpertStyle(params, styles);
    const core::ReferenceProfile plan = core::PlanExpertMotion(model.hand(), params, style);
    core::SpinTask task(model.hand(), params, plan, true, std::nullopt);
    // one robot and one disk: the teacher's demos differ in style and sensor noise only
    TrialSetup setup;
    setup.max_duration_s = params.timeline.end_s;
    setup.seed = TrialSeed(seed, m);
    setup.vary_world = false;
    const TrialResult r = RunTrial(model, params, task, plan.q_rad.row(0).transpose(), setup);
    core::Demonstration d;
    d.input = r.trace.t_s;
    d.values.resize(r.trace.samples(), 8);
    d.values.leftCols(4) = r.trace.q_rad;
    d.values.rightCols(4) = r.trace.f_N;
    rec.demos.demos.push_back(std::move(d));
    rec.timelines.push_back(plan.timeline);
    rec.outcomes.push_back(r.outcome);
  }
  return rec;
}

SpinMotion ExpertMotionPlan(const SpinModel& model, const core::SpinParams& params) {
  SpinMotion m;
  m.reference = core::PlanExpertMotion(model.hand(), params, core::NominalExpertStyle(params));
  m.expert = true;
  return m;
}

TrialResult RunSpin(SpinModel& model, const core::SpinParams& params, const SpinMotion& motion,
                    std::uint64_t seed, bool record_trace) {
  core::SpinTask task(model.hand(), params, motion.reference, motion.expert, std::nullopt);
  TrialSetup setup;
  setup.seed = seed;
  setup.record_trace = record_trace;
  setup.stop_when_settled = false;
  if (params.bearing_friction_Nm > 0.0) {
    // the disk stops by itself: measure where
    setup.max_duration_s = 15.0;
    setup.stop_when_still_after_s = motion.reference.timeline.return_end_s;
  } else {
    setup.max_duration_s = params.spin_window_s;
  }
  return RunTrial(model, params, task, motion.reference.q_rad.row(0).transpose(), setup);
}

TrialResult RunCatch(SpinModel& model, const core::SpinParams& params, const SpinMotion& motion,
                     VisionBackend& vision, double target_deg, double delay_s, std::uint64_t seed,
                     bool record_trace) {
  core::SpinTask task(model.hand(), params, motion.reference, motion.expert,
                      core::CatchPlan{target_deg * kDegToRad, delay_s});
  TrialSetup setup;
  setup.seed = seed;
  setup.record_trace = record_trace;
  setup.vision = &vision;
  setup.target_deg = target_deg;
  // a 180 deg catch ends near 3 s; leave room for a slow learned profile
  setup.max_duration_s = motion.reference.timeline.return_end_s + 2.0;
  TrialResult r = RunTrial(model, params, task, motion.reference.q_rad.row(0).transpose(), setup);
  r.outcome.fire_time_s = task.fire_time_s();
  return r;
}

TrialResult RunGaiting(SpinModel& model, const core::SpinParams& params, VisionBackend& vision,
                       double target_deg, std::uint64_t seed, bool record_trace) {
  core::FingerGaitingTask task(model.hand(), params, target_deg * kDegToRad);
  TrialSetup setup;
  setup.seed = seed;
  setup.record_trace = record_trace;
  setup.vision = &vision;
  setup.target_deg = target_deg;
  // rounds of ~2 s for every max_roll_deg, plus slack
  setup.max_duration_s = 5.0 + 2.5 * std::ceil(target_deg / params.gaiting.max_roll_deg);
  return RunTrial(model, params, task, core::FingerGaitingTask::StartPose(model.hand(), params), setup);
}

std::vector<core::IlcIteration> LearnCatchDelay(SpinModel& model, const core::SpinParams& params,
                                                const SpinMotion& motion, VisionBackend& vision,
                                                std::uint64_t seed, double* learned_delay_s,
                                                const std::function<void(int, int)>& progress) {
  core::CatchDelayIlc ilc(params.ilc.gain_s_per_deg, params.ilc.initial_delay_s, params.ilc.target_deg);
  for (int k = 0; k < params.ilc.iterations; ++k) {
    const TrialResult r = RunCatch(model, params, motion, vision, params.ilc.target_deg, ilc.delay_s(),
                                   TrialSeed(seed, k), false);
    ilc.Update(r.outcome.final_deg);
    if (progress) progress(k + 1, params.ilc.iterations);
  }
  if (learned_delay_s) *learned_delay_s = ilc.delay_s();
  return ilc.history();
}

}  // namespace hst::spin
