// skilltrainer-cli guide: one guided run along a skill's GMR reproduction on a device, through
// the 1 kHz servo loop: the PID moves the grip to the start, follows the GMR mean at the recorded
// speed and releases. The follow phase streams to the trial CSV (t,x,y,z,vx,vy,vz,fx,fy,fz,
// buttons; fx..fz the force commanded after the safety filter), which is then scored against the
// model; the report has the tracking error, the loop statistics and the peak force against the cap.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/cli/device_cli.h"
#include "core/csv_io.h"
#include "core/error.h"
#include "core/gmr_reference.h"
#include "core/model_io.h"
#include "core/scoring.h"
#include "devices/simulated_falcon.h"

namespace hst::cli::device {

namespace {

// clang-format off
struct GuideOptions {
  DeviceOptions device;
  std::string model;                     // skill model JSON
  std::string out;                       // trial CSV
  std::string gains = "default";         // default | paper | paper-literal
  double time_scale = 1.0;               // follow-phase duration multiplier
  double gain = 1.0;                     // force multiplier of this trial
  bool assist = false;                   // assist as needed
  double cap_N = 4.0;                    // user force cap
  double duration_s = 0.0;               // follow duration before time_scale; 0 = from the model
  std::string eyes = "open";             // a simulated novice's condition
  bool json = false;
};
// clang-format on

core::PidGains GainsByName(const std::string& name) {
  if (name == "paper") return core::PaperPidGains();
  if (name == "paper-literal") return core::PaperPidGainsLiteralSi();
  return core::DefaultGuidancePidGains();
}

// the model columns of x, y, z
std::vector<int> PositionColumns(const core::SkillModel& model, const std::string& file) {
  std::vector<int> columns;
  for (const char* axis : {"x", "y", "z"}) {
    const auto it = std::find(model.features.begin() + 1, model.features.end(), axis);
    if (it == model.features.end()) {
      std::string list;
      for (const std::string& f : model.output_names()) list += (list.empty() ? "" : ", ") + f;
      throw core::InputError(file + ": guidance needs a model with outputs x, y, z (this one has: " + list + ")");
    }
    columns.push_back(static_cast<int>(it - model.features.begin()));
  }
  return columns;
}

// reference seconds per unit of the model's input: 1 when the input is time as recorded, else
// the demos' mean duration spread over the input range
double SecondsPerInput(const core::SkillModel& model, const core::InputRange& range, double duration_s) {
  const double span = range.max - range.min;
  if (duration_s > 0.0) return duration_s / span;
  if (model.preprocessing.time == core::TimeNormalisation::kKeep) return 1.0;
  if (!model.expected_duration || !(*model.expected_duration > 0.0)) {
    UsageError("--duration", "the model's input is normalised time and it stores no expected duration: give --duration S");
  }
  return *model.expected_duration / span;
}

struct RunFigures {
  double max_error_m = 0.0;              // largest |set-point - grip| in the follow phase
  double peak_force_N = 0.0;             // largest |force written|
  long clamped_ticks = 0;                // ticks where the safety filter cut the request
  long follow_ticks = 0;
};

void RunGuide(const GuideOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  const core::SkillModel model = core::LoadSkillModel(o.model);
  const core::InputRange range = core::DefaultInputRange(model);
  core::GmrReferenceOptions ref_options;
  ref_options.position_columns = PositionColumns(model, o.model);
  ref_options.seconds_per_input = SecondsPerInput(model, range, o.duration_s);
  core::ReferenceTrajectory reference = core::ReferenceFromGmr(model.gmm, range.min, range.max, ref_options);
  const double reference_s = reference.duration_s();

  std::unique_ptr<dev::HapticDevice> device = OpenDevice(o.device, 1);
  const bool realtime = RunsInRealTime(*device, o.device);
  const auto* sim = dynamic_cast<const dev::SimulatedFalcon*>(device.get());
  const bool novice = sim && sim->hand() && std::string(sim->hand()->kind()) == "novice";

  dev::RecorderOptions ro;
  ro.writer_thread = realtime;
  dev::Recorder recorder(ro);
  dev::ServoConfig config;
  config.safety.user_cap_N = o.cap_N;
  dev::ServoLoop loop(*device, config);
  loop.AttachRecorder(&recorder);
  loop.SetTrajectory(std::move(reference));
  if (novice) {
    dev::OperatorCommand condition;
    condition.type = dev::OperatorCommandType::kSetCondition;
    condition.eyes_open = o.eyes == "open";
    loop.Send(dev::ServoCommand::Operator(condition));
  }
  core::GuidanceOptions guidance;
  guidance.gains = GainsByName(o.gains);
  guidance.time_scale = o.time_scale;
  guidance.gain = o.gain;
  guidance.assist.enabled = o.assist;

  RunFigures figures;
  std::vector<dev::ServoSnapshot> ticks;
  dev::ServoSnapshot last;
  bool recording = false, followed = false;
  std::string fault;
  Progress progress("guide");
  {
    LoopDriver driver(loop, &recorder, realtime);
    driver.Idle(0.1);  // the hand takes hold of the grip
    loop.Send(dev::ServoCommand::StartGuidance(guidance));
    const double limit_s = driver.latest().t_s + 30.0 + reference_s * o.time_scale + guidance.settle_s + guidance.release_s;
    bool started = false;
    while (true) {
      driver.Advance(&ticks);
      for (const dev::ServoSnapshot& s : ticks) {
        figures.peak_force_N = std::max(figures.peak_force_N, s.f_cmd_D_N.norm());
        if (s.safety.clamped) ++figures.clamped_ticks;
        if (s.guidance.phase == core::GuidancePhase::kFollow) {
          figures.max_error_m = std::max(figures.max_error_m, s.guidance.error_m);
          ++figures.follow_ticks;
        }
        if (s.safety.fault != dev::ServoFault::kNone && fault.empty()) {
          fault = std::string(dev::ServoFaultName(s.safety.fault)) + " (" + s.safety.reason + ")";
        }
      }
      last = driver.latest();
      const core::GuidancePhase phase = last.guidance.phase;
      if (phase != core::GuidancePhase::kIdle) started = true;
      // the trial is the follow phase: the recorder starts and stops at the next tick
      if (phase == core::GuidancePhase::kFollow && !recording && !followed) {
        recorder.StartFile(o.out);
        recording = followed = true;
      } else if (phase != core::GuidancePhase::kFollow && recording) {
        recorder.Stop();
        recording = false;
      }
      if (started && (phase == core::GuidancePhase::kDone || phase == core::GuidancePhase::kIdle)) break;
      if (!fault.empty() || last.t_s > limit_s) break;
      progress.Show(std::string(core::GuidancePhaseName(phase)) + " " + Fixed(100.0 * last.guidance.progress, 0) + "%");
    }
    if (recording) recorder.Stop();
    driver.Idle(0.01);  // the stop request reaches the recorder
  }
  recorder.StopWriterThread();
  recorder.Pump();
  device->Close();
  const std::string write_error = recorder.TakeError();
  if (!write_error.empty()) throw std::runtime_error("writing the trial: " + write_error);
  if (!fault.empty()) {
    throw std::runtime_error("the safety filter stopped the guidance at " + Fixed(last.t_s, 3) + " s: " + fault + "; " +
                             LoopLine(last, realtime, loop.realtime_scheduling()));
  }
  if (last.guidance.phase != core::GuidancePhase::kDone || !followed) {
    throw std::runtime_error("the guidance did not finish (phase " + std::string(core::GuidancePhaseName(last.guidance.phase)) +
                             " at " + Fixed(last.t_s, 2) + " s)");
  }

  // score the trial as the model's demos were scored, when it has the model's outputs
  std::optional<core::TrialScore> score;
  std::string score_note;
  const std::vector<std::string> columns = core::ReadCsvHeader(o.out);
  const std::vector<std::string> outputs = model.output_names();
  const bool scorable = std::all_of(outputs.begin(), outputs.end(), [&](const std::string& c) {
    return std::find(columns.begin(), columns.end(), c) != columns.end();
  });
  if (scorable) {
    core::CsvReadOptions read;
    read.input_column = "t";
    read.channels = outputs;
    core::Demonstration trial = core::ReadDemoSet(o.out, read).demos.front();
    // recorded seconds from 0 onto the model's input axis
    trial.input = (trial.input.array() / ref_options.seconds_per_input + range.min).matrix();
    score = core::ScoreTrial(model, trial);
  } else {
    score_note = "not scored: the model's outputs are not all trial columns";
  }

  const double limit_N = std::min(o.cap_N, loop.spec().max_force_N);
  const bool fifo = loop.realtime_scheduling();
  const double wall_s = SecondsSince(wall_start);
  Json score_json = nullptr;
  if (score) {
    score_json = {{"loglik_mean", score->loglik_mean},
                  {"expected_loglik_mean", model.expected_loglik_mean ? Json(*model.expected_loglik_mean) : Json(nullptr)},
                  {"rmse", score->rmse},
                  {"dtw", score->dtw},
                  {"duration", score->duration},
                  {"duration_error", score->duration_error ? Json(*score->duration_error) : Json(nullptr)}};
  }
  if (o.json) {
    PrintJson({{"device", o.device.spec},
               {"device_name", loop.spec().name},
               {"model", o.model},
               {"trial", o.out},
               {"gains", o.gains},
               {"gains_clamped", last.guidance_gains_clamped},
               {"reference_duration_s", reference_s},
               {"time_scale", o.time_scale},
               {"follow_ticks", figures.follow_ticks},
               {"tracking_rms_error_m", last.guidance.follow_rms_error_m},
               {"tracking_max_error_m", figures.max_error_m},
               {"peak_force_N", figures.peak_force_N},
               {"force_limit_N", limit_N},
               {"clamped_ticks", figures.clamped_ticks},
               {"score", score_json},
               {"score_note", score_note},
               {"loop", LoopJson(last, realtime, fifo)},
               {"seconds", wall_s}});
    return;
  }
  std::printf("guided %s along %s (%s gains%s), %s s reference x %s\n", o.device.spec.c_str(), o.model.c_str(),
              o.gains.c_str(), last.guidance_gains_clamped ? ", clamped to the device's stability limits" : "",
              Fixed(reference_s, 2).c_str(), Fixed(o.time_scale, 2).c_str());
  std::printf("tracking error: RMS %s mm, max %s mm over %ld follow ticks\n",
              Fixed(1e3 * last.guidance.follow_rms_error_m, 3).c_str(), Fixed(1e3 * figures.max_error_m, 3).c_str(),
              figures.follow_ticks);
  std::printf("force: peak %s N, limit %s N (cap %s N, device %s N), clamped on %ld ticks\n",
              Fixed(figures.peak_force_N, 3).c_str(), Fixed(limit_N, 2).c_str(), Fixed(o.cap_N, 2).c_str(),
              Fixed(loop.spec().max_force_N, 2).c_str(), figures.clamped_ticks);
  if (score) {
    std::printf("score: log-likelihood %s per point%s, RMS %s mm, DTW %s mm, duration %s s%s\n",
                Short(score->loglik_mean).c_str(),
                model.expected_loglik_mean ? (" (teacher's demos: " + Short(*model.expected_loglik_mean) + ")").c_str() : "",
                Fixed(1e3 * score->rmse, 3).c_str(), Fixed(1e3 * score->dtw, 3).c_str(), Fixed(score->duration, 3).c_str(),
                score->duration_error ? (" (" + Fixed(*score->duration_error, 3) + " against the demos)").c_str() : "");
  } else {
    std::printf("%s\n", score_note.c_str());
  }
  std::printf("trial: %s\n%s\n", o.out.c_str(), LoopLine(last, realtime, fifo).c_str());
}

}  // namespace

void RegisterGuideCommand(CLI::App& app) {
  auto o = std::make_shared<GuideOptions>();
  CLI::App* g = app.add_subcommand(
      "guide", "one guided run along a model's GMR reproduction on a device (PID at 1 kHz): tracking error and score");
  AddDeviceOptions(g, &o->device);
  g->add_option("--model", o->model, "skill model (JSON) with outputs x, y, z")->required();
  g->add_option("--out", o->out, "trial CSV of the follow phase (t,x,y,z,vx,vy,vz,fx,fy,fz,buttons)")->required();
  g->add_option("--gains", o->gains, "PID preset: default (tuned on the simulated Falcon), paper (N/cm), paper-literal")
      ->check(CLI::IsMember({"default", "paper", "paper-literal"}))
      ->capture_default_str();
  g->add_option("--time-scale", o->time_scale, "follow-phase duration multiplier (2 = half speed)")
      ->check(CLI::Range(0.1, 20.0))
      ->capture_default_str();
  g->add_option("--gain", o->gain, "force multiplier of this trial (fading schedules)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  g->add_flag("--assist", o->assist, "assist as needed: little force inside the GMR tube");
  g->add_option("--cap", o->cap_N, "user force cap, N (clamped to the device limit)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  g->add_option("--duration", o->duration_s, "follow duration, s, before --time-scale (default: the model's)")
      ->check(CLI::PositiveNumber);
  g->add_option("--eyes", o->eyes, "a simulated novice practises with eyes open or closed")
      ->check(CLI::IsMember({"open", "closed"}))
      ->capture_default_str();
  g->add_flag("--json", o->json, "print one JSON object");
  g->callback([o] { RunGuide(*o); });
}

}  // namespace hst::cli::device
