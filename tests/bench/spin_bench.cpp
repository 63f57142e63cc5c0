// The hand-spinning simulation's speed: a 3 s trial (spin, coast, catch at 180 deg) with each
// vision back-end, and its parts. "x_realtime" is simulated seconds per wall second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "app/osmesa_context.h"
#include "core/scripted_expert.h"
#include "core/spin_controller.h"
#include "devices/spinning/aruco_vision.h"
#include "devices/spinning/spin_experiment.h"

namespace {

using namespace hst;

constexpr double kTrialSeconds = 3.0;

// one 3 s trial: the expert's spin and a catch at 180 deg, run to the end of the window
void RunThreeSecondTrial(spin::SpinModel& model, const core::SpinParams& p, const core::ReferenceProfile& plan,
                         spin::VisionBackend& vision, std::uint64_t seed) {
  core::SpinTask task(model.hand(), p, plan, true, core::CatchPlan{M_PI, 0.12});
  spin::TrialSetup setup;
  setup.max_duration_s = kTrialSeconds;
  setup.stop_when_settled = false;
  setup.seed = seed;
  setup.vision = &vision;
  setup.record_trace = true;
  benchmark::DoNotOptimize(spin::RunTrial(model, p, task, plan.q_rad.row(0).transpose(), setup));
}

void BM_TrialTruthVision(benchmark::State& state) {
  spin::SpinModel model;
  const core::SpinParams p;
  const core::ReferenceProfile plan = core::PlanExpertMotion(model.hand(), p, core::NominalExpertStyle(p));
  spin::TruthVision vision(p.vision.noise_sd_deg * M_PI / 180);
  std::uint64_t seed = 1;
  for (auto _ : state) RunThreeSecondTrial(model, p, plan, vision, seed++);
  state.counters["x_realtime"] = benchmark::Counter(kTrialSeconds * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrialTruthVision)->Unit(benchmark::kMillisecond);

// the GL context lives for the whole program: MuJoCo's renderer needs one current
app::OsmesaContext& Gl() {
  static app::OsmesaContext* gl = [] {
    auto* c = new app::OsmesaContext;
    std::string error;
    if (!c->Create(640, 480, &error)) throw std::runtime_error(error);
    return c;
  }();
  return *gl;
}

void BM_TrialRenderedVision(benchmark::State& state) {
  Gl();
  spin::SpinModel model;
  const core::SpinParams p;
  const core::ReferenceProfile plan = core::PlanExpertMotion(model.hand(), p, core::NominalExpertStyle(p));
  spin::ArucoVision vision(model);
  std::uint64_t seed = 1;
  for (auto _ : state) RunThreeSecondTrial(model, p, plan, vision, seed++);
  state.counters["x_realtime"] = benchmark::Counter(kTrialSeconds * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrialRenderedVision)->Unit(benchmark::kMillisecond)->Iterations(3);

// one camera frame: render 640x480, read back, detect the tag
void BM_RenderAndDetect(benchmark::State& state) {
  Gl();
  spin::SpinModel model;
  spin::ArucoVision vision(model);
  core::SpinRandom noise(1);
  double angle = 0.0;
  for (auto _ : state) {
    model.PoseDiskForRendering(angle += 0.3);
    benchmark::DoNotOptimize(vision.MeasureAngle(model, noise));
  }
}
BENCHMARK(BM_RenderAndDetect)->Unit(benchmark::kMillisecond);

// the physics step alone, and the controller alone
void BM_PhysicsStep(benchmark::State& state) {
  spin::SpinModel model;
  const core::SpinParams p;
  model.Reset(core::OpenPose(model.hand(), p));
  for (auto _ : state) model.Step();
}
BENCHMARK(BM_PhysicsStep);

void BM_ControlLaw(benchmark::State& state) {
  spin::SpinModel model;
  const core::SpinParams p;
  const core::ReferenceProfile plan = core::PlanExpertMotion(model.hand(), p, core::NominalExpertStyle(p));
  core::HandSensors s;
  s.q_rad = plan.At(1.0).q_rad;
  double t = 0.0;
  for (auto _ : state) {
    const core::HandReference ref = plan.At(t);
    benchmark::DoNotOptimize(core::ControlTorques(model.hand(), p.gains, s, ref));
    t = t > 2.9 ? 0.0 : t + 0.001;
  }
}
BENCHMARK(BM_ControlLaw);

void BM_PlanExpertMotion(benchmark::State& state) {
  spin::SpinModel model;
  const core::SpinParams p;
  for (auto _ : state) benchmark::DoNotOptimize(core::PlanExpertMotion(model.hand(), p, core::NominalExpertStyle(p)));
}
BENCHMARK(BM_PlanExpertMotion)->Unit(benchmark::kMillisecond);

}  // namespace
