#include "app/spin_service.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "devices/spinning/spin_experiment.h"
#include "devices/spinning/spin_model.h"
#include "devices/spinning/spin_study.h"
#include "devices/spinning/vision_backend.h"

namespace hst::app {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// thrown out of a progress callback when the app closes during a job
struct Cancelled {};

std::string Fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

const core::LearnedProfile& ProfileOf(const core::SpinSession& s, int method) {
  for (const core::LearnedProfile& p : s.profiles)
    if (p.method == ui::kSpinMethods[method]) return p;
  throw std::runtime_error(std::string("the ") + ui::kSpinMethods[method] + " profile was not learned");
}

std::shared_ptr<ui::SpinTrial> Trial(std::string title, ui::SpinJob job, spin::TrialResult r, double delay_s = 0.0) {
  auto t = std::make_shared<ui::SpinTrial>();
  t->title = std::move(title);
  t->job = job;
  t->trace = std::move(r.trace);
  t->outcome = r.outcome;
  t->delay_s = delay_s;
  return t;
}

}  // namespace

SimulatedSpinService::SimulatedSpinService() : SimulatedSpinService(spin::DefaultSpinModelPath()) {}

SimulatedSpinService::SimulatedSpinService(const std::string& model_path) {
  try {
    model_ = std::make_unique<spin::SpinModel>(model_path);
  } catch (const std::exception& e) {
    load_error_ = std::string("the hand-spinning model did not load: ") + e.what();
  }
}

SimulatedSpinService::~SimulatedSpinService() {
  cancel_ = true;
  if (worker_.joinable()) worker_.join();
}

bool SimulatedSpinService::busy() const {
  std::lock_guard lock(mutex_);
  return busy_;
}

void SimulatedSpinService::Submit(ui::SpinJob job, const ui::SpinSettings& settings) {
  {
    std::lock_guard lock(mutex_);
    if (busy_ || !model_) return;
    busy_ = true;
    finished_ = false;
    stage_ = "starting";
    done_ = total_ = 0;
    error_.clear();
  }
  if (worker_.joinable()) worker_.join();  // the previous job has ended (busy_ was false)
  worker_ = std::thread([this, job, settings] { Run(job, settings); });
}

void SimulatedSpinService::Report(const std::string& stage, int done, int total) {
  if (cancel_) throw Cancelled{};
  std::lock_guard lock(mutex_);
  stage_ = stage;
  done_ = done;
  total_ = total;
}

void SimulatedSpinService::Update(ui::SpinState* state) {
  std::lock_guard lock(mutex_);
  state->service_available = model_ != nullptr;
  if (model_) state->hand = model_->hand();
  else if (state->error.empty()) state->error = load_error_;
  if (busy_) {
    state->stage = stage_;
    state->done = done_;
    state->total = total_;
  }
  if (!finished_) return;
  finished_ = false;
  state->running.reset();
  state->error = error_;
  state->session = session_;
  state->trial = trial_;
  ++state->results;
}

void SimulatedSpinService::Run(ui::SpinJob job, ui::SpinSettings g) {
  spin::SpinModel& model = *model_;
  spin::StudyOptions o;
  o.seed = g.seed;
  o.demos = g.demos;
  o.trials = g.trials;
  o.learn.K = g.K;
  o.learn.sweep = g.K <= 0;
  o.learn.criterion = g.criterion;
  o.progress = [this](const std::string& stage, int done, int total) { Report(stage, done, total); };
  const core::SpinParams& p = o.params;
  spin::TruthVision vision(p.vision.noise_sd_deg * kDegToRad);

  core::SpinSession s;
  std::shared_ptr<const ui::SpinTrial> trial;
  int fitted_K = -1;
  core::SelectionMethod fitted_criterion = g.criterion;
  {
    std::lock_guard lock(mutex_);
    if (session_) s = *session_;
    trial = trial_;
    fitted_K = fitted_K_;
    fitted_criterion = fitted_criterion_;
  }
  s.params = p;
  s.seed = g.seed;
  s.vision_backend = vision.name();

  // what a job needs and is missing runs first
  const auto record = [&] {
    spin::RecordSessionDemos(model, o, &s);
    s.profiles.clear();
    s.selection.clear();
    s.chosen_k = {};
    s.K = 0;
    s.k_reason.clear();
    fitted_K = -1;
  };
  const auto clear_results = [&] {
    s.spin_table.clear();
    s.catch_table.clear();
    s.gaiting_table.clear();
    s.ilc.clear();
    s.learned_delay_s = 0.0;
    s.catch_profile.clear();
    s.example_traces.clear();
  };
  const auto fit = [&] {
    if (s.demos.demos.empty() || s.demos.demo_count() != g.demos) record();
    spin::LearnSessionProfiles(o, &s);
    fitted_K = g.K;
    fitted_criterion = g.criterion;
    clear_results();
  };
  const auto need_profiles = [&] {
    const bool stale = s.demos.demo_count() != g.demos || fitted_K != g.K || (g.K <= 0 && fitted_criterion != g.criterion);
    if (s.profiles.empty() || stale) fit();
  };
  const auto learn_delay = [&](const spin::SpinMotion& motion, const std::string& method) {
    s.ilc = spin::LearnCatchDelay(model, p, motion, vision, g.seed, &s.learned_delay_s,
                                  [&](int k, int n) { Report("ILC of T_a", k, n); });
    s.catch_profile = method;
  };

  std::string error;
  try {
    switch (job) {
      case ui::SpinJob::kRecordDemos:
        record();
        clear_results();
        trial = nullptr;
        break;
      case ui::SpinJob::kFit: fit(); break;
      case ui::SpinJob::kRun: {
        need_profiles();
        const core::LearnedProfile& prof = ProfileOf(s, g.method);
        Report("spinning with " + prof.method, 0, 1);
        trial = Trial("spin with " + prof.method, job, spin::RunSpin(model, p, {prof.reference, false}, g.seed));
        break;
      }
      case ui::SpinJob::kIlc:
      case ui::SpinJob::kCatch: {
        need_profiles();
        const core::LearnedProfile& prof = ProfileOf(s, g.method);
        const spin::SpinMotion motion{prof.reference, false};
        if (job == ui::SpinJob::kIlc || s.ilc.empty() || s.catch_profile != prof.method) learn_delay(motion, prof.method);
        // the ILC shows its last catch at its own phi_d; a catch goes to the chosen one
        const double target = job == ui::SpinJob::kIlc ? p.ilc.target_deg : g.target_deg;
        Report("catching at " + Fixed(target, 0) + "°", 0, 1);
        trial = Trial("catch at " + Fixed(target, 0) + "° with " + prof.method + ", T_a " + Fixed(s.learned_delay_s, 3) + " s",
                      job, spin::RunCatch(model, p, motion, vision, target, s.learned_delay_s, g.seed), s.learned_delay_s);
        break;
      }
      case ui::SpinJob::kGaiting:
        Report("finger gaiting to " + Fixed(g.target_deg, 0) + "°", 0, 1);
        trial = Trial("finger gaiting to " + Fixed(g.target_deg, 0) + "°", job,
                      spin::RunGaiting(model, p, vision, g.target_deg, g.seed));
        break;
      case ui::SpinJob::kStudy: {
        spin::RunStudy(model, vision, o, &s);
        fitted_K = g.K;
        fitted_criterion = g.criterion;
        // the study's own catch trial at the chosen phi_d when it ran one
        const std::string name = "catch " + std::to_string(static_cast<int>(std::lround(g.target_deg)));
        for (auto& [trace_name, trace] : s.example_traces)
          if (trace_name == name) {
            spin::TrialResult r{trace, {}};
            for (const core::TargetRow& row : s.catch_table)
              if (std::abs(row.target_deg - g.target_deg) < 1e-9 && !row.trials.empty()) r.outcome = row.trials[0];
            trial = Trial("study: catch at " + Fixed(g.target_deg, 0) + "° with " + s.catch_profile, job, std::move(r),
                          s.learned_delay_s);
          }
        break;
      }
    }
  } catch (const Cancelled&) {
    error = "cancelled";
  } catch (const std::exception& e) {
    error = std::string(ui::SpinJobName(job)) + " failed: " + e.what();
  }

  std::lock_guard lock(mutex_);
  if (error.empty()) {
    session_ = std::make_shared<const core::SpinSession>(std::move(s));
    trial_ = std::move(trial);
    fitted_K_ = fitted_K;
    fitted_criterion_ = fitted_criterion;
  }
  error_ = error;
  busy_ = false;
  finished_ = true;
}

}  // namespace hst::app
