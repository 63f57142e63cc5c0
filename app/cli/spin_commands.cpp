// skilltrainer-cli spin ...: the thesis' hand-spinning experiment on the simulated two-finger hand
// (issue 6). Every subcommand prints a readable report, or one JSON object with --json.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "app/osmesa_context.h"
#include "core/error.h"
#include "core/spin_session.h"
#include "devices/spinning/aruco_vision.h"
#include "devices/spinning/camera_check.h"
#include "devices/spinning/marker_texture.h"
#include "devices/spinning/spin_experiment.h"
#include "devices/spinning/spin_files.h"
#include "devices/spinning/spin_report.h"
#include "devices/spinning/spin_study.h"

namespace hst::cli {
namespace {

using Json = nlohmann::json;
constexpr double kDegToRad = M_PI / 180.0;

// options every spin subcommand shares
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

// the camera; a rendered one gets an off-screen OSMesa context that lives as long as it
struct Camera {
  std::unique_ptr<app::OsmesaContext> gl;
  std::unique_ptr<spin::VisionBackend> backend;
};

Camera MakeCamera(const SpinCommon& c, const spin::SpinModel& model, const core::SpinParams& p) {
  Camera cam;
  if (c.vision == "rendered") {
    cam.gl = std::make_unique<app::OsmesaContext>();
    std::string error;
    if (!cam.gl->Create(p.vision.width_px, p.vision.height_px, &error)) throw std::runtime_error(error);
    cam.backend = std::make_unique<spin::ArucoVision>(model);
  } else {
    cam.backend = std::make_unique<spin::TruthVision>(p.vision.noise_sd_deg * kDegToRad);
  }
  return cam;
}

// a one-line progress indicator on stderr, only on a terminal
class ProgressLine {
 public:
  ProgressLine() : active_(::isatty(STDERR_FILENO) == 1) {}
  ~ProgressLine() {
    if (active_ && drawn_) std::fprintf(stderr, "\r\033[K");
  }
  void Show(const std::string& stage, int done, int total) {
    if (!active_) return;
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && done < total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    drawn_ = true;
    std::fprintf(stderr, "\r\033[K%s: %d/%d", stage.c_str(), done, total);
    std::fflush(stderr);
  }

 private:
  bool active_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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

std::string F(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// --- spin demos -------------------------------------------------------------------------------
struct DemosArgs {
  SpinCommon common;
  int count = 4;
  std::string out;
};

void RunDemos(const DemosArgs& a) {
  spin::SpinModel model(a.common.model_path);
  const core::SpinParams p = Params(a.common);
  const spin::DemoRecording rec = spin::RecordDemonstrations(model, p, a.count, a.common.seed);
  core::SpinSession s;
  s.demos = rec.demos;
  s.demo_outcomes = rec.outcomes;
  if (!a.out.empty()) {
    // the report's demonstration file: demo, t, then the 8 channels
    std::string csv = "demo,t";
    for (const std::string& c : rec.demos.channels) csv += "," + c;
    csv += "\n";
    char buf[48];
    for (size_t m = 0; m < rec.demos.demos.size(); ++m) {
      const core::Demonstration& d = rec.demos.demos[m];
      for (int i = 0; i < d.samples(); ++i) {
        csv += std::to_string(m + 1);
        std::snprintf(buf, sizeof(buf), ",%.17g", d.input(i));
        csv += buf;
        for (Eigen::Index c = 0; c < d.values.cols(); ++c) {
          std::snprintf(buf, sizeof(buf), ",%.17g", d.values(i, c));
          csv += buf;
        }
        csv += "\n";
      }
    }
    spin::WriteTextAtomic(a.out, csv);
  }
  if (a.common.json) {
    Json demos = Json::array();
    for (const core::TrialOutcome& o : rec.outcomes) demos.push_back(OutcomeJson(o));
    std::puts(Json{{"M", rec.demos.demo_count()},
                   {"T", rec.demos.demos.empty() ? 0 : rec.demos.demos[0].samples()},
                   {"channels", rec.demos.channels},
                   {"demos", demos},
                   {"out", a.out}}
                  .dump()
                  .c_str());
    return;
  }
  std::printf("%d demonstrations by the scripted expert, %d samples each at 1 kHz (channels t", rec.demos.demo_count(),
              rec.demos.demos.empty() ? 0 : rec.demos.demos[0].samples());
  for (const std::string& c : rec.demos.channels) std::printf(" %s", c.c_str());
  std::printf(")\n");
  for (size_t m = 0; m < rec.outcomes.size(); ++m)
    std::printf("  demo %zu: released at %s deg/s, disk at %s deg after 3 s, peak torque %s N m\n", m + 1,
                F(rec.outcomes[m].release_speed_deg_per_s, 1).c_str(), F(rec.outcomes[m].final_deg, 1).c_str(),
                F(rec.outcomes[m].peak_torque_Nm, 2).c_str());
  if (!a.out.empty()) std::printf("written to %s\n", a.out.c_str());
}

// --- spin run ---------------------------------------------------------------------------------
struct RunArgs {
  SpinCommon common;
  int trials = 1;
  std::string trace;
};

void RunRun(const RunArgs& a) {
  spin::SpinModel model(a.common.model_path);
  const core::SpinParams p = Params(a.common);
  const spin::SpinMotion motion = spin::ExpertMotionPlan(model, p);
  core::SpinRow row;
  row.method = "expert";
  Json trials = Json::array();
  for (int i = 0; i < a.trials; ++i) {
    const spin::TrialResult r = spin::RunSpin(model, p, motion, a.common.seed + i, i == 0 && !a.trace.empty());
    row.total_deg.push_back(r.outcome.final_deg);
    trials.push_back(OutcomeJson(r.outcome));
    if (i == 0 && !a.trace.empty()) spin::WriteTextAtomic(a.trace, spin::TraceCsv(r.trace));
  }
  core::Summarize(&row);
  if (a.common.json) {
    std::puts(Json{{"profile", row.method}, {"trials", trials}, {"median_deg", row.median_deg}, {"max_deg", row.max_deg},
                   {"min_deg", row.min_deg}}
                  .dump()
                  .c_str());
    return;
  }
  const char* window = p.bearing_friction_Nm > 0 ? "where the disk came to rest" : "after the 3 s profile";
  std::printf("spin without catching (%s), %d trial(s): total angle %s\n", row.method.c_str(), a.trials, window);
  for (size_t i = 0; i < row.total_deg.size(); ++i)
    std::printf("  trial %zu: %s deg (released at %s deg/s)\n", i + 1, F(row.total_deg[i], 1).c_str(),
                F(trials[i]["release_speed_deg_per_s"].get<double>(), 1).c_str());
  if (a.trials > 1)
    std::printf("median %s deg, max %s, min %s\n", F(row.median_deg, 1).c_str(), F(row.max_deg, 1).c_str(), F(row.min_deg, 1).c_str());
  if (!a.trace.empty()) std::printf("trace of trial 1 written to %s\n", a.trace.c_str());
}

// --- spin catch / gaiting -----------------------------------------------------------------------
struct TargetArgs {
  SpinCommon common;
  double target_deg = 90.0;
  double delay_s = 0.12;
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
    std::puts(j.dump().c_str());
    return;
  }
  std::printf("%s to phi_d = %s deg, %zu trial(s)\n", what, F(row.target_deg, 1).c_str(), row.trials.size());
  for (size_t i = 0; i < row.trials.size(); ++i)
    std::printf("  trial %zu: stopped at %s deg (error %+.2f deg) after %s s%s\n", i + 1,
                F(row.trials[i].final_deg, 2).c_str(), row.trials[i].error_deg, F(row.trials[i].completion_s, 3).c_str(),
                row.trials[i].finished ? "" : "  [did not finish]");
  std::printf("average final angle %s deg, average time %s s, mean |error| %s deg\n", F(row.mean_final_deg, 2).c_str(),
              F(row.mean_time_s, 3).c_str(), F(row.mean_error_deg, 2).c_str());
}

void RunCatchCommand(const TargetArgs& a) {
  spin::SpinModel model(a.common.model_path);
  const core::SpinParams p = Params(a.common);
  Camera cam = MakeCamera(a.common, model, p);
  const spin::SpinMotion motion = spin::ExpertMotionPlan(model, p);
  core::TargetRow row;
  row.target_deg = a.target_deg;
  ProgressLine progress;
  for (int i = 0; i < a.trials; ++i) {
    const spin::TrialResult r = spin::RunCatch(model, p, motion, *cam.backend, a.target_deg, a.delay_s,
                                               a.common.seed + i, i == 0 && !a.trace.empty());
    row.trials.push_back(r.outcome);
    if (i == 0 && !a.trace.empty()) spin::WriteTextAtomic(a.trace, spin::TraceCsv(r.trace));
    progress.Show("catching", i + 1, a.trials);
  }
  core::Summarize(&row);
  PrintTargetRow("catch (eq. 5.1)", row, {{"delay_s", a.delay_s}, {"vision", cam.backend->name()}, {"profile", "expert"}},
                 a.common.json);
}

void RunGaitingCommand(const TargetArgs& a) {
  spin::SpinModel model(a.common.model_path);
  const core::SpinParams p = Params(a.common);
  Camera cam = MakeCamera(a.common, model, p);
  core::TargetRow row;
  row.target_deg = a.target_deg;
  ProgressLine progress;
  for (int i = 0; i < a.trials; ++i) {
    const spin::TrialResult r = spin::RunGaiting(model, p, *cam.backend, a.target_deg, a.common.seed + i,
                                                 i == 0 && !a.trace.empty());
    row.trials.push_back(r.outcome);
    if (i == 0 && !a.trace.empty()) spin::WriteTextAtomic(a.trace, spin::TraceCsv(r.trace));
    progress.Show("finger gaiting", i + 1, a.trials);
  }
  core::Summarize(&row);
  PrintTargetRow("finger gaiting", row, {{"vision", cam.backend->name()}, {"max_roll_deg", p.gaiting.max_roll_deg}},
                 a.common.json);
}

// --- spin ilc ---------------------------------------------------------------------------------
struct IlcArgs {
  SpinCommon common;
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
  ProgressLine progress;
  double learned = 0.0;
  const auto history = spin::LearnCatchDelay(model, p, spin::ExpertMotionPlan(model, p), *cam.backend, a.common.seed,
                                             &learned, [&](int k, int n) { progress.Show("ILC of T_a", k, n); });
  if (a.common.json) {
    Json its = Json::array();
    for (const core::IlcIteration& it : history)
      its.push_back({{"iteration", it.iteration}, {"delay_s", it.delay_s}, {"final_deg", it.final_deg}, {"error_deg", it.error_deg}});
    std::puts(Json{{"target_deg", a.target_deg}, {"gain_s_per_deg", a.gain_s_per_deg}, {"vision", cam.backend->name()},
                   {"iterations", its}, {"learned_delay_s", learned}}
                  .dump()
                  .c_str());
    return;
  }
  std::printf("iterative learning of T_a at phi_d = %s deg (T_a <- T_a + %g s/deg x (phi_final - phi_d))\n",
              F(a.target_deg, 1).c_str(), a.gain_s_per_deg);
  for (const core::IlcIteration& it : history)
    std::printf("  %2d  T_a %.4f s  final %7.2f deg  error %+6.2f deg\n", it.iteration, it.delay_s, it.final_deg, it.error_deg);
  std::printf("learned T_a = %.4f s (thesis: 0.129 s in 12 iterations)\n", learned);
}

// --- spin study -------------------------------------------------------------------------------
struct StudyArgs {
  SpinCommon common;
  std::string out;
  int trials = 10;
  bool no_camera = false;
};

void RunStudyCommand(const StudyArgs& a, const std::string& command) {
  const auto t0 = std::chrono::steady_clock::now();
  spin::SpinModel model(a.common.model_path);
  spin::StudyOptions o;
  o.params = Params(a.common);
  o.seed = a.common.seed;
  o.trials = a.trials;
  ProgressLine progress;
  o.progress = [&](const std::string& stage, int done, int total) { progress.Show(stage, done, total); };
  Camera cam = MakeCamera(a.common, model, o.params);
  core::SpinSession session;
  spin::RunStudy(model, *cam.backend, o, &session);

  // the rendered camera, checked in one closed-loop catch (and drawn for the report)
  spin::CameraCheck camera;
  if (!a.no_camera) {
    progress.Show("rendered camera check", 0, 1);
    if (!cam.gl) {
      cam.gl = std::make_unique<app::OsmesaContext>();
      std::string error;
      if (!cam.gl->Create(o.params.vision.width_px, o.params.vision.height_px, &error)) throw std::runtime_error(error);
    }
    camera = spin::RunCameraCheck(model, o.params, spin::CatchMotion(model, session), 180.0, session.learned_delay_s,
                                  o.seed + 77);
    progress.Show("rendered camera check", 1, 1);
  }
  const double seconds = Seconds(t0);
  const std::vector<std::string> files = spin::WriteStudyReport(session, camera, seconds, command, a.out);
  if (a.common.json) {
    Json j = Json::parse(spin::SessionJson(session, camera, seconds));
    j["out"] = a.out;
    j["files"] = files;
    std::puts(j.dump().c_str());
    return;
  }
  std::printf("hand-spinning study (seed %llu, vision %s) in %.1f s; report in %s/report.md\n",
              static_cast<unsigned long long>(o.seed), session.vision_backend.c_str(), seconds, a.out.c_str());
  std::printf("\nTable 4.1 analogue, spin without catching (deg): median / max / min   [thesis]\n");
  for (const core::SpinRow& r : session.spin_table)
    std::printf("  %-12s %6.1f / %6.1f / %6.1f   [%s]\n", r.method.c_str(), r.median_deg, r.max_deg, r.min_deg,
                r.thesis_median_deg > 0 ? (F(r.thesis_median_deg, 0) + " / " + F(r.thesis_max_deg, 0) + " / " + F(r.thesis_min_deg, 0)).c_str() : "-");
  std::printf("\nILC: T_a = %.4f s after %zu iterations   [thesis 0.129 s, 12 iterations]\n", session.learned_delay_s,
              session.ilc.size());
  auto rows = [](const char* title, const std::vector<core::TargetRow>& table) {
    std::printf("\n%s: final angle / time / mean |error|   [thesis]\n", title);
    for (const core::TargetRow& r : table)
      std::printf("  %5.0f deg: %7.2f deg / %6.3f s / %5.2f deg   [%.2f / %.3f / %.2f]\n", r.target_deg, r.mean_final_deg,
                  r.mean_time_s, r.mean_error_deg, r.thesis_final_deg, r.thesis_time_s, r.thesis_error_deg);
  };
  rows(("Table 5.1 analogue, catching with " + session.catch_profile).c_str(), session.catch_table);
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

  auto run = std::make_shared<RunArgs>();
  CLI::App* r = spin->add_subcommand("run", "spin the disk without catching (thesis Table 4.1)");
  AddCommon(r, &run->common, false);
  r->add_option("--trials", run->trials, "trials (seeds seed, seed+1, ...)")->check(CLI::Range(1, 1000))->capture_default_str();
  r->add_option("--trace", run->trace, "write trial 1's 1 kHz trace as CSV");
  r->callback([run] { RunRun(*run); });

  auto catching = std::make_shared<TargetArgs>();
  CLI::App* c = spin->add_subcommand("catch", "spin and catch at a desired angle (thesis eq. 5.1, Table 5.1)");
  AddCommon(c, &catching->common, true);
  c->add_option("--target", catching->target_deg, "desired angle phi_d in degrees")->check(CLI::Range(30.0, 360.0))->capture_default_str();
  c->add_option("--delay", catching->delay_s, "catch delay T_a in seconds (learn it with `spin ilc`)")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  c->add_option("--trials", catching->trials, "trials")->check(CLI::Range(1, 1000))->capture_default_str();
  c->add_option("--trace", catching->trace, "write trial 1's 1 kHz trace as CSV");
  c->callback([catching] { RunCatchCommand(*catching); });

  auto ilc = std::make_shared<IlcArgs>();
  CLI::App* i = spin->add_subcommand("ilc", "learn the catch delay T_a by iterative learning control (eq. 5.3)");
  AddCommon(i, &ilc->common, true);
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
  s->add_option("--out", study->out, "report folder (created)")->required();
  s->add_option("--trials", study->trials, "trials per profile and per target (thesis: 10)")->check(CLI::Range(1, 1000))->capture_default_str();
  s->add_flag("--no-camera", study->no_camera, "skip the rendered-camera check and its figure");
  s->callback([study] {
    std::string command = "skilltrainer-cli spin study --out " + study->out;
    if (study->common.seed != 1) command += " --seed " + std::to_string(study->common.seed);
    if (study->trials != 10) command += " --trials " + std::to_string(study->trials);
    if (study->common.vision != "truth") command += " --vision " + study->common.vision;
    if (study->common.bearing_friction_Nm > 0) command += " --bearing-friction " + F(study->common.bearing_friction_Nm, 3);
    RunStudyCommand(*study, command);
  });

  auto marker_out = std::make_shared<std::string>();
  CLI::App* m = spin->add_subcommand("marker", "write the disk's ArUco texture (DICT_4X4_50 id 0) as PNG");
  m->add_option("--out", *marker_out, "PNG file, e.g. assets/spinning/aruco_4x4_50_id0.png")->required();
  m->callback([marker_out] {
    spin::WriteMarkerTexture(*marker_out);
    std::printf("ArUco DICT_4X4_50 id %d texture written to %s\n", spin::kMarkerId, marker_out->c_str());
  });
}

}  // namespace hst::cli
