// skilltrainer-cli spin ...: the thesis' hand-spinning experiment on the simulated two-finger hand
// (issue 6). Every subcommand prints a readable report, or one JSON object with --json.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/osmesa_context.h"
#include "core/atomic_file.h"
#include "core/csv_io.h"
#include "core/model_selection.h"
#include "core/spin_profiles.h"
#include "core/spin_session.h"
#include "devices/spinning/aruco_vision.h"
#include "devices/spinning/camera_check.h"
#include "devices/spinning/marker_texture.h"
#include "devices/spinning/spin_experiment.h"
#include "devices/spinning/spin_report.h"
#include "devices/spinning/spin_study.h"

namespace hst::cli {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// ------------------------------------------------------------------------------------------------
// options shared by the subcommands

struct SpinCommon {
  std::string model_path = spin::DefaultSpinModelPath();
  std::uint64_t seed = 1;
  double bearing_friction_Nm = 0.0;
  std::string vision = "truth";
  bool json = false;
};

void AddCommon(CLI::App* sub, SpinCommon* c, bool with_vision) {
  sub->add_option("--model", c->model_path, "MJCF model of the hand and disk")->capture_default_str();
  sub->add_option("--seed", c->seed, "seed of every random variation (same seed, same result)")->capture_default_str();
  sub->add_option("--bearing-friction", c->bearing_friction_Nm,
                  "Coulomb friction of the disk bearing in N m (0: viscous only, the default)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  if (with_vision)
    sub->add_option("--vision", c->vision, "camera back-end: truth (true angle + noise) or rendered (MuJoCo + aruco)")
        ->check(CLI::IsMember({"truth", "rendered"}))
        ->capture_default_str();
  sub->add_flag("--json", c->json, "print one JSON object instead of the report");
}

core::SpinParams Params(const SpinCommon& c) {
  core::SpinParams p;
  p.bearing_friction_Nm = c.bearing_friction_Nm;
  return p;
}

// what a trial plays, and how the learners run
struct MotionArgs {
  std::string method = "expert";  // expert | gmm | dtw | hmm (run, catch, ilc); all | ... (fit)
  std::string profile;            // a profile CSV (spin fit --out writes them); overrides method
  std::string demos;              // fit: learn from this recording instead of the expert's
  int count = 4;                  // demonstrations to record
  int K = 0;                      // 0: by the criterion
  std::string criterion = "bic-lambda";
  int kmax = 12;
  double lambda = 0.01;
};

void AddLearnOptions(CLI::App* sub, MotionArgs* m) {
  sub->add_option("--count", m->count, "demonstrations to record and learn from (thesis M = 4)")
      ->check(CLI::Range(1, 50))
      ->capture_default_str();
  sub->add_option("--k", m->K, "components (GMM) and states (HMM); 0: chosen by --criterion")
      ->check(CLI::Range(0, 60))
      ->capture_default_str();
  sub->add_option("--criterion", m->criterion, "what picks K: bic-lambda (the thesis'), bic, aic or caic")
      ->check(CLI::IsMember({"bic-lambda", "bic", "aic", "caic"}))
      ->capture_default_str();
  sub->add_option("--kmax", m->kmax, "largest K of the criterion sweep")->check(CLI::Range(1, 60))->capture_default_str();
  sub->add_option("--lambda", m->lambda, "BIC_lambda's penalty scale (thesis 0.01)")->check(CLI::Range(0.0, 10.0))->capture_default_str();
}

void AddMotionOptions(CLI::App* sub, MotionArgs* m) {
  sub->add_option("--method", m->method,
                  "the motion: expert (the scripted teacher's plan) or a profile learned from fresh "
                  "demonstrations by gmm (GMM/GMR), dtw (GMM+DTW/GMR) or hmm (HMM/GMRa)")
      ->check(CLI::IsMember({"expert", "gmm", "dtw", "hmm"}))
      ->capture_default_str();
  sub->add_option("--profile", m->profile, "play this profile CSV (t, q11 q12 q21 q22, fn1 ft1 fn2 ft2) instead")
      ->check(CLI::ExistingFile);
  AddLearnOptions(sub, m);
}

const char* MethodName(const std::string& method) {
  return method == "gmm" ? "GMM/GMR" : method == "dtw" ? "GMM+DTW/GMR" : method == "hmm" ? "HMM/GMRa" : "expert";
}

// with_sweep: the command reports the component sweep; otherwise it runs only to choose K
core::SpinLearnOptions LearnOptions(const MotionArgs& m, std::uint64_t seed, bool with_sweep) {
  core::SpinLearnOptions o;
  o.K = m.K;
  o.sweep = with_sweep || m.K <= 0;
  o.criterion = *core::ParseSelectionMethod(m.criterion);
  o.kmax = m.kmax;
  o.lambda = m.lambda;
  o.seed = seed;
  o.gmm = m.method == "all" || m.method == "gmm";
  o.dtw = m.method == "all" || m.method == "dtw";
  o.hmm = m.method == "all" || m.method == "hmm";
  return o;
}

// a progress line for staged work: "stage done/total"
std::function<void(const std::string&, int, int)> ShowOn(Progress& progress) {
  return [&progress](const std::string& stage, int done, int total) {
    progress.Show(stage + " " + std::to_string(done) + "/" + std::to_string(total));
  };
}

core::DemoSet ReadSpinDemos(const std::string& path) {
  core::CsvReadOptions read;
  read.input_column = "t";
  read.channels = core::SpinChannels();
  read.min_samples = 100;
  return core::ReadDemoSet(path, read);
}

// the motion a trial plays, with the name it goes by
struct Motion {
  spin::SpinMotion motion;
  std::string name;
};

Motion MotionFor(const MotionArgs& m, spin::SpinModel& model, const core::SpinParams& p, std::uint64_t seed,
                 Progress& progress) {
  if (!m.profile.empty()) return {{core::ProfileFromTable(ReadSpinDemos(m.profile), m.profile), false}, m.profile};
  if (m.method == "expert") return {spin::ExpertMotionPlan(model, p), "expert"};
  spin::StudyOptions o;
  o.params = p;
  o.seed = seed;
  o.demos = m.count;
  o.learn = LearnOptions(m, seed, false);
  o.progress = ShowOn(progress);
  core::SpinSession s;
  spin::RecordSessionDemos(model, o, &s);
  spin::LearnSessionProfiles(o, &s);
  for (const core::LearnedProfile& prof : s.profiles)
    if (prof.method == MethodName(m.method)) return {{prof.reference, false}, prof.method};
  throw std::runtime_error(std::string("the ") + MethodName(m.method) + " profile was not learned");
}

// the camera; a rendered one gets an off-screen OSMesa context that lives as long as it
struct Camera {
  std::unique_ptr<app::OsmesaContext> gl;
  std::unique_ptr<spin::VisionBackend> backend;
};

std::unique_ptr<app::OsmesaContext> MakeGl(const core::SpinParams& p) {
  auto gl = std::make_unique<app::OsmesaContext>();
  std::string error;
  if (!gl->Create(p.vision.width_px, p.vision.height_px, &error)) throw std::runtime_error(error);
  return gl;
}

Camera MakeCamera(const SpinCommon& c, const spin::SpinModel& model, const core::SpinParams& p) {
  Camera cam;
  if (c.vision == "rendered") {
    cam.gl = MakeGl(p);
    cam.backend = std::make_unique<spin::ArucoVision>(model);
  } else {
    cam.backend = std::make_unique<spin::TruthVision>(p.vision.noise_sd_deg * kDegToRad);
  }
  return cam;
}

Json OutcomeJson(const core::TrialOutcome& o) {
  return {{"final_deg", o.final_deg},
          {"error_deg", o.error_deg},
          {"time_s", o.completion_s},
          {"fire_time_s", std::isfinite(o.fire_time_s) ? Json(o.fire_time_s) : Json(nullptr)},
          {"release_speed_deg_per_s", o.release_speed_deg_per_s},
          {"peak_speed_deg_per_s", o.peak_speed_deg_per_s},
          {"peak_torque_Nm", o.peak_torque_Nm},
          {"peak_normal_N", o.peak_normal_N},
          {"max_friction_ratio", o.max_friction_ratio},
          {"finished", o.finished},
          {"stable", o.stable}};
}

// ------------------------------------------------------------------------------------------------
// spin demos

struct DemosArgs {
  SpinCommon common;
  int count = 4;
  std::string out;
};

void RunDemos(const DemosArgs& a) {
  spin::SpinModel model(a.common.model_path);
  const spin::DemoRecording rec = spin::RecordDemonstrations(model, Params(a.common), a.count, a.common.seed);
  if (!a.out.empty()) core::WriteDemoSetCsv(a.out, rec.demos);
  if (a.common.json) {
    Json demos = Json::array();
    for (const core::TrialOutcome& o : rec.outcomes) demos.push_back(OutcomeJson(o));
    PrintJson({{"M", rec.demos.demo_count()},
               {"T", rec.demos.demos.empty() ? 0 : rec.demos.demos[0].samples()},
               {"channels", rec.demos.channels},
               {"demos", demos},
               {"out", a.out}});
    return;
  }
  std::printf("%d demonstrations by the scripted expert, %d samples each at 1 kHz (t", rec.demos.demo_count(),
              rec.demos.demos.empty() ? 0 : rec.demos.demos[0].samples());
  for (const std::string& c : rec.demos.channels) std::printf(" %s", c.c_str());
  std::printf(")\n");
  for (size_t m = 0; m < rec.outcomes.size(); ++m)
    std::printf("  demo %zu: released at %s deg/s, disk at %s deg after 3 s, peak torque %s N m\n", m + 1,
                Fixed(rec.outcomes[m].release_speed_deg_per_s, 1).c_str(), Fixed(rec.outcomes[m].final_deg, 1).c_str(),
                Fixed(rec.outcomes[m].peak_torque_Nm, 2).c_str());
  if (!a.out.empty()) std::printf("written to %s\n", a.out.c_str());
}

// ------------------------------------------------------------------------------------------------
// spin fit

struct FitArgs {
  SpinCommon common;
  MotionArgs learn;
  std::string out;
};

void RunFit(const FitArgs& a) {
  spin::SpinModel model(a.common.model_path);
  spin::StudyOptions o;
  o.params = Params(a.common);
  o.seed = a.common.seed;
  o.demos = a.learn.count;
  o.learn = LearnOptions(a.learn, a.common.seed, true);
  Progress progress("spin fit");
  o.progress = ShowOn(progress);
  core::SpinSession s;
  s.params = o.params;
  s.seed = o.seed;
  if (!a.learn.demos.empty()) s.demos = ReadSpinDemos(a.learn.demos);
  else spin::RecordSessionDemos(model, o, &s);
  spin::LearnSessionProfiles(o, &s);
  // one spin per profile: how far it turns the disk in the window
  std::vector<double> spin_deg;
  for (const core::LearnedProfile& p : s.profiles)
    spin_deg.push_back(spin::RunSpin(model, o.params, spin::SpinMotion{p.reference, false}, o.seed, false).outcome.final_deg);
  const std::vector<std::string> files = a.out.empty() ? std::vector<std::string>{} : spin::WriteProfiles(s, a.out);
  if (a.common.json) {
    Json sweep = Json::array();
    for (const core::CriterionRow& r : s.selection)
      sweep.push_back({{"K", r.K}, {"loglik", r.loglik}, {"aic", r.aic}, {"bic", r.bic}, {"caic", r.caic}, {"bic_lambda", r.bic_lambda}});
    Json profiles = Json::array();
    for (size_t i = 0; i < s.profiles.size(); ++i) {
      const core::LearnedProfile& p = s.profiles[i];
      profiles.push_back({{"method", p.method}, {"K", p.K}, {"k_criterion", p.k_criterion}, {"iterations", p.iterations},
                          {"fit_seconds", p.fit_seconds}, {"spin_deg", spin_deg[i]},
                          {"release_s", p.reference.timeline.release_start_s}});
    }
    PrintJson({{"M", s.demos.demo_count()},
               {"selection", sweep},
               {"chosen", {{"aic", s.chosen_k.aic}, {"bic", s.chosen_k.bic}, {"caic", s.chosen_k.caic}, {"bic_lambda", s.chosen_k.bic_lambda}}},
               {"K", s.K},
               {"reason", s.k_reason},
               {"profiles", profiles},
               {"out", a.out},
               {"files", files}});
    return;
  }
  std::printf("learned from %d demonstrations%s (t + 4 joint angles + 4 tip forces, %d samples each)\n", s.demos.demo_count(),
              a.learn.demos.empty() ? " by the scripted expert" : (" in " + a.learn.demos).c_str(),
              s.demos.demos.empty() ? 0 : s.demos.demos[0].samples());
  if (!s.selection.empty()) {
    std::printf("\n   K       log L         AIC         BIC        CAIC  BIC_lambda\n");
    for (const core::CriterionRow& r : s.selection)
      std::printf("  %2d %11.0f %11.0f %11.0f %11.0f %11.0f\n", r.K, r.loglik, r.aic, r.bic, r.caic, r.bic_lambda);
    std::printf("chosen K: AIC %d, BIC %d, CAIC %d, BIC_lambda %d\n", s.chosen_k.aic, s.chosen_k.bic, s.chosen_k.caic,
                s.chosen_k.bic_lambda);
  }
  std::printf("used K = %d (%s)\n\n", s.K, s.k_reason.c_str());
  for (size_t i = 0; i < s.profiles.size(); ++i) {
    const core::LearnedProfile& p = s.profiles[i];
    std::printf("  %-12s K %2d, %3d iterations, %s s; spins the disk to %s deg in %s s\n", p.method.c_str(), p.K,
                p.iterations, Fixed(p.fit_seconds, 2).c_str(), Fixed(spin_deg[i], 1).c_str(), Fixed(o.params.spin_window_s, 1).c_str());
  }
  if (!files.empty()) std::printf("\nwritten to %s: %zu files (profile_*.csv play with --profile)\n", a.out.c_str(), files.size());
}

// ------------------------------------------------------------------------------------------------
// spin run

struct RunArgs {
  SpinCommon common;
  MotionArgs motion;
  int trials = 1;
  std::string trace;
};

void RunRun(const RunArgs& a) {
  spin::SpinModel model(a.common.model_path);
  const core::SpinParams p = Params(a.common);
  Progress progress("spin run");
  const Motion motion = MotionFor(a.motion, model, p, a.common.seed, progress);
  core::SpinRow row;
  row.method = motion.name;
  Json trials = Json::array();
  for (int i = 0; i < a.trials; ++i) {
    const bool trace = i == 0 && !a.trace.empty();
    const spin::TrialResult r = spin::RunSpin(model, p, motion.motion, a.common.seed + i, trace);
    row.total_deg.push_back(r.outcome.final_deg);
    trials.push_back(OutcomeJson(r.outcome));
    if (trace) core::WriteFileAtomic(a.trace, spin::TraceCsv(r.trace));
  }
  core::Summarize(&row);
  if (a.common.json) {
    PrintJson({{"profile", row.method}, {"trials", trials}, {"median_deg", row.median_deg}, {"max_deg", row.max_deg},
               {"min_deg", row.min_deg}, {"bearing_friction_Nm", p.bearing_friction_Nm}});
    return;
  }
  const char* window = p.bearing_friction_Nm > 0 ? "where the disk came to rest" : "at the end of the 3 s profile";
  std::printf("spin without catching (%s), %d trial(s): total angle %s\n", row.method.c_str(), a.trials, window);
  for (size_t i = 0; i < row.total_deg.size(); ++i)
    std::printf("  trial %zu: %s deg (released at %s deg/s)\n", i + 1, Fixed(row.total_deg[i], 1).c_str(),
                Fixed(trials[i]["release_speed_deg_per_s"].get<double>(), 1).c_str());
  if (a.trials > 1)
    std::printf("median %s deg, max %s, min %s\n", Fixed(row.median_deg, 1).c_str(), Fixed(row.max_deg, 1).c_str(),
                Fixed(row.min_deg, 1).c_str());
  if (!a.trace.empty()) std::printf("trace of trial 1 written to %s\n", a.trace.c_str());
}

// ------------------------------------------------------------------------------------------------
// spin catch, spin gaiting

struct TargetArgs {
  SpinCommon common;
  MotionArgs motion;
  double target_deg = 90.0;
  double delay_s = 0.125;
  int trials = 1;
  std::string trace;
};

void PrintTargetRow(const char* what, const core::TargetRow& row, const Json& extra, bool json) {
  if (json) {
    Json trials = Json::array();
    for (const core::TrialOutcome& o : row.trials) trials.push_back(OutcomeJson(o));
    Json j{{"target_deg", row.target_deg}, {"mean_final_deg", row.mean_final_deg}, {"mean_time_s", row.mean_time_s},
           {"mean_error_deg", row.mean_error_deg}, {"rms_error_deg", row.rms_error_deg}, {"trials", trials}};
    j.update(extra);
    PrintJson(j);
    return;
  }
  std::printf("%s to phi_d = %s deg, %zu trial(s)\n", what, Fixed(row.target_deg, 1).c_str(), row.trials.size());
  for (size_t i = 0; i < row.trials.size(); ++i)
    std::printf("  trial %zu: stopped at %s deg (error %+.2f deg) after %s s%s\n", i + 1,
                Fixed(row.trials[i].final_deg, 2).c_str(), row.trials[i].error_deg, Fixed(row.trials[i].completion_s, 3).c_str(),
                row.trials[i].finished ? "" : "  [did not finish]");
  std::printf("average final angle %s deg, average time %s s, mean |error| %s deg\n", Fixed(row.mean_final_deg, 2).c_str(),
              Fixed(row.mean_time_s, 3).c_str(), Fixed(row.mean_error_deg, 2).c_str());
}

void RunCatchCommand(const TargetArgs& a) {
  spin::SpinModel model(a.common.model_path);
  const core::SpinParams p = Params(a.common);
  Camera cam = MakeCamera(a.common, model, p);
  Progress progress("spin catch");
  const Motion motion = MotionFor(a.motion, model, p, a.common.seed, progress);
  core::TargetRow row;
  row.target_deg = a.target_deg;
  for (int i = 0; i < a.trials; ++i) {
    const bool trace = i == 0 && !a.trace.empty();
    const spin::TrialResult r =
        spin::RunCatch(model, p, motion.motion, *cam.backend, a.target_deg, a.delay_s, a.common.seed + i, trace);
    row.trials.push_back(r.outcome);
    if (trace) core::WriteFileAtomic(a.trace, spin::TraceCsv(r.trace));
    ShowOn(progress)("catching", i + 1, a.trials);
  }
  core::Summarize(&row);
  PrintTargetRow("catch (eq. 5.1)", row, {{"delay_s", a.delay_s}, {"vision", cam.backend->name()}, {"profile", motion.name}},
                 a.common.json);
}

void RunGaitingCommand(const TargetArgs& a) {
  spin::SpinModel model(a.common.model_path);
  const core::SpinParams p = Params(a.common);
  Camera cam = MakeCamera(a.common, model, p);
  Progress progress("spin gaiting");
  core::TargetRow row;
  row.target_deg = a.target_deg;
  for (int i = 0; i < a.trials; ++i) {
    const bool trace = i == 0 && !a.trace.empty();
    const spin::TrialResult r = spin::RunGaiting(model, p, *cam.backend, a.target_deg, a.common.seed + i, trace);
    row.trials.push_back(r.outcome);
    if (trace) core::WriteFileAtomic(a.trace, spin::TraceCsv(r.trace));
    ShowOn(progress)("finger gaiting", i + 1, a.trials);
  }
  core::Summarize(&row);
  PrintTargetRow("finger gaiting", row, {{"vision", cam.backend->name()}, {"max_roll_deg", p.gaiting.max_roll_deg}},
                 a.common.json);
}

// ------------------------------------------------------------------------------------------------
// spin ilc

struct IlcArgs {
  SpinCommon common;
  MotionArgs motion;
  double target_deg = 90.0;
  double initial_delay_s = 0.05;
  double gain_s_per_deg = 0.001;
  int iterations = 20;
};

void RunIlcCommand(const IlcArgs& a) {
  spin::SpinModel model(a.common.model_path);
  core::SpinParams p = Params(a.common);
  p.ilc.target_deg = a.target_deg;
  p.ilc.initial_delay_s = a.initial_delay_s;
  p.ilc.gain_s_per_deg = a.gain_s_per_deg;
  p.ilc.iterations = a.iterations;
  Camera cam = MakeCamera(a.common, model, p);
  Progress progress("spin ilc");
  const Motion motion = MotionFor(a.motion, model, p, a.common.seed, progress);
  double learned = 0.0;
  const auto history = spin::LearnCatchDelay(model, p, motion.motion, *cam.backend, a.common.seed, &learned,
                                             [&](int k, int n) { ShowOn(progress)("ILC of T_a", k, n); });
  if (a.common.json) {
    Json its = Json::array();
    for (const core::IlcIteration& it : history)
      its.push_back({{"iteration", it.iteration}, {"delay_s", it.delay_s}, {"final_deg", it.final_deg}, {"error_deg", it.error_deg}});
    PrintJson({{"target_deg", a.target_deg}, {"gain_s_per_deg", a.gain_s_per_deg}, {"vision", cam.backend->name()},
               {"profile", motion.name}, {"iterations", its}, {"learned_delay_s", learned}});
    return;
  }
  std::printf("iterative learning of T_a at phi_d = %s deg with %s (T_a <- T_a + %g s/deg x (phi_final - phi_d))\n",
              Fixed(a.target_deg, 1).c_str(), motion.name.c_str(), a.gain_s_per_deg);
  for (const core::IlcIteration& it : history)
    std::printf("  %2d  T_a %.4f s  final %7.2f deg  error %+6.2f deg\n", it.iteration, it.delay_s, it.final_deg, it.error_deg);
  std::printf("learned T_a = %.4f s (thesis: 0.129 s in 12 iterations)\n", learned);
}

// ------------------------------------------------------------------------------------------------
// spin study

struct StudyArgs {
  SpinCommon common;
  MotionArgs learn;
  std::string out;
  int trials = 10;
  bool no_camera = false;
};

std::string StudyCommand(const StudyArgs& a) {
  std::string c = "skilltrainer-cli spin study --out " + a.out;
  if (a.common.seed != 1) c += " --seed " + std::to_string(a.common.seed);
  if (a.trials != 10) c += " --trials " + std::to_string(a.trials);
  if (a.common.vision != "truth") c += " --vision " + a.common.vision;
  if (a.common.bearing_friction_Nm > 0) c += " --bearing-friction " + Fixed(a.common.bearing_friction_Nm, 3);
  if (a.learn.K > 0) c += " --k " + std::to_string(a.learn.K);
  if (a.no_camera) c += " --no-camera";
  return c;
}

void RunStudyCommand(const StudyArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  spin::SpinModel model(a.common.model_path);
  spin::StudyOptions o;
  o.params = Params(a.common);
  o.seed = a.common.seed;
  o.trials = a.trials;
  o.demos = a.learn.count;
  MotionArgs all = a.learn;
  all.method = "all";
  o.learn = LearnOptions(all, a.common.seed, true);
  Progress progress("spin study");
  o.progress = ShowOn(progress);
  Camera cam = MakeCamera(a.common, model, o.params);
  core::SpinSession session;
  spin::RunStudy(model, *cam.backend, o, &session);

  // the rendered camera, checked in one closed-loop catch (and drawn for the report)
  spin::CameraCheck camera;
  if (!a.no_camera) {
    ShowOn(progress)("rendered camera check", 0, 1);
    if (!cam.gl) cam.gl = MakeGl(o.params);
    camera = spin::RunCameraCheck(model, o.params, spin::CatchMotion(model, session), 180.0, session.learned_delay_s,
                                  o.seed + 77);
  }
  const double seconds = SecondsSince(t0);
  const std::vector<std::string> files = spin::WriteStudyReport(session, camera, seconds, StudyCommand(a), a.out);
  if (a.common.json) {
    Json j = Json::parse(spin::SessionJson(session, camera, seconds));
    j["out"] = a.out;
    j["files"] = files;
    PrintJson(j);
    return;
  }
  std::printf("hand-spinning study (seed %llu, vision %s) in %s s; report in %s/report.md\n",
              static_cast<unsigned long long>(o.seed), session.vision_backend.c_str(), Fixed(seconds, 1).c_str(), a.out.c_str());
  std::printf("\nK = %d (%s)\n", session.K, session.k_reason.c_str());
  std::printf("\nTable 4.1 analogue, spin without catching (deg): median / max / min   [thesis]\n");
  for (const core::SpinRow& r : session.spin_table)
    std::printf("  %-12s %6.1f / %6.1f / %6.1f   [%s]\n", r.method.c_str(), r.median_deg, r.max_deg, r.min_deg,
                r.thesis_median_deg > 0
                    ? (Fixed(r.thesis_median_deg, 0) + " / " + Fixed(r.thesis_max_deg, 0) + " / " + Fixed(r.thesis_min_deg, 0)).c_str()
                    : "-");
  std::printf("\nILC: T_a = %.4f s after %zu iterations   [thesis 0.129 s, 12 iterations]\n", session.learned_delay_s,
              session.ilc.size());
  auto rows = [](const std::string& title, const std::vector<core::TargetRow>& table) {
    std::printf("\n%s: final angle / time / mean |error|   [thesis]\n", title.c_str());
    for (const core::TargetRow& r : table)
      std::printf("  %5.0f deg: %7.2f deg / %6.3f s / %5.2f deg   [%.2f / %.3f / %.2f]\n", r.target_deg, r.mean_final_deg,
                  r.mean_time_s, r.mean_error_deg, r.thesis_final_deg, r.thesis_time_s, r.thesis_error_deg);
  };
  rows("Table 5.1 analogue, catching with " + session.catch_profile, session.catch_table);
  rows("Table 5.2 analogue, finger gaiting", session.gaiting_table);
  if (camera.available)
    std::printf("\nrendered camera: %d frames, %d missed, aruco error rms %.3f deg, %.1f ms per frame\n", camera.frames,
                camera.missed, camera.rms_error_deg, camera.ms_per_frame);
}

}  // namespace

void RegisterSpinCommands(CLI::App& app) {
  CLI::App* spin = app.add_subcommand("spin", "the thesis' hand-spinning experiment on the simulated two-finger hand");
  spin->require_subcommand(1);

  auto demos = std::make_shared<DemosArgs>();
  CLI::App* d = spin->add_subcommand("demos", "record demonstrations by the scripted expert (kinesthetic teaching)");
  AddCommon(d, &demos->common, false);
  d->add_option("--count", demos->count, "number of demonstrations M")->check(CLI::Range(1, 100))->capture_default_str();
  d->add_option("--out", demos->out, "write them as CSV (demo, t, q11 q12 q21 q22, fn1 ft1 fn2 ft2)");
  d->callback([demos] { RunDemos(*demos); });

  auto fit = std::make_shared<FitArgs>();
  CLI::App* f = spin->add_subcommand("fit", "learn spinning profiles: GMM/GMR, GMM+DTW/GMR, HMM/GMRa, K by every criterion");
  AddCommon(f, &fit->common, false);
  fit->learn.method = "all";
  f->add_option("--method", fit->learn.method, "learners: all, gmm, dtw or hmm")
      ->check(CLI::IsMember({"all", "gmm", "dtw", "hmm"}))
      ->capture_default_str();
  f->add_option("--demos", fit->learn.demos, "learn from this demonstration CSV (as `spin demos --out` writes)")
      ->check(CLI::ExistingPath);
  AddLearnOptions(f, &fit->learn);
  f->add_option("--out", fit->out, "write the demos, the profiles, the sweep and their figures into this folder");
  f->callback([fit] { RunFit(*fit); });

  auto run = std::make_shared<RunArgs>();
  CLI::App* r = spin->add_subcommand("run", "spin the disk without catching (thesis Table 4.1)");
  AddCommon(r, &run->common, false);
  AddMotionOptions(r, &run->motion);
  r->add_option("--trials", run->trials, "trials (seeds seed, seed+1, ...)")->check(CLI::Range(1, 1000))->capture_default_str();
  r->add_option("--trace", run->trace, "write trial 1's 1 kHz trace as CSV");
  r->callback([run] { RunRun(*run); });

  auto catching = std::make_shared<TargetArgs>();
  CLI::App* c = spin->add_subcommand("catch", "spin and catch at a desired angle (thesis eq. 5.1, Table 5.1)");
  AddCommon(c, &catching->common, true);
  AddMotionOptions(c, &catching->motion);
  c->add_option("--target", catching->target_deg, "desired angle phi_d in degrees")->check(CLI::Range(30.0, 360.0))->capture_default_str();
  c->add_option("--delay", catching->delay_s, "catch delay T_a in seconds (learn it with `spin ilc`)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_option("--trials", catching->trials, "trials")->check(CLI::Range(1, 1000))->capture_default_str();
  c->add_option("--trace", catching->trace, "write trial 1's 1 kHz trace as CSV");
  c->callback([catching] { RunCatchCommand(*catching); });

  auto ilc = std::make_shared<IlcArgs>();
  CLI::App* i = spin->add_subcommand("ilc", "learn the catch delay T_a by iterative learning control (eq. 5.3)");
  AddCommon(i, &ilc->common, true);
  AddMotionOptions(i, &ilc->motion);
  i->add_option("--target", ilc->target_deg, "phi_d of the learning trials, degrees")->check(CLI::Range(30.0, 360.0))->capture_default_str();
  i->add_option("--initial-delay", ilc->initial_delay_s, "T_a of the first trial, seconds")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  i->add_option("--gain", ilc->gain_s_per_deg, "learning gain Gamma, s/deg")->check(CLI::Range(1e-6, 0.01))->capture_default_str();
  i->add_option("--iterations", ilc->iterations, "trials")->check(CLI::Range(1, 1000))->capture_default_str();
  i->callback([ilc] { RunIlcCommand(*ilc); });

  auto gaiting = std::make_shared<TargetArgs>();
  CLI::App* g = spin->add_subcommand("gaiting", "reach a desired angle by finger gaiting (thesis Table 5.2)");
  AddCommon(g, &gaiting->common, true);
  g->add_option("--target", gaiting->target_deg, "desired angle phi_d in degrees")->check(CLI::Range(1.0, 720.0))->capture_default_str();
  g->add_option("--trials", gaiting->trials, "trials")->check(CLI::Range(1, 1000))->capture_default_str();
  g->add_option("--trace", gaiting->trace, "write trial 1's 1 kHz trace as CSV");
  g->callback([gaiting] { RunGaitingCommand(*gaiting); });

  auto study = std::make_shared<StudyArgs>();
  CLI::App* s = spin->add_subcommand("study", "the whole experiment: Tables 4.1, 5.1, 5.2 and the figures as a report");
  AddCommon(s, &study->common, true);
  AddLearnOptions(s, &study->learn);
  s->add_option("--out", study->out, "report folder (created)")->required();
  s->add_option("--trials", study->trials, "trials per profile and per target (thesis: 10)")->check(CLI::Range(1, 1000))->capture_default_str();
  s->add_flag("--no-camera", study->no_camera, "skip the rendered-camera check and its figure");
  s->callback([study] { RunStudyCommand(*study); });

  auto marker_out = std::make_shared<std::string>();
  CLI::App* m = spin->add_subcommand("marker", "write the disk's ArUco texture (DICT_4X4_50 id 0) as PNG");
  m->add_option("--out", *marker_out, "PNG file, e.g. assets/spinning/aruco_4x4_50_id0.png")->required();
  m->callback([marker_out] {
    spin::WriteMarkerTexture(*marker_out);
    std::printf("ArUco DICT_4X4_50 id %d texture written to %s\n", spin::kMarkerId, marker_out->c_str());
  });
}

}  // namespace hst::cli
