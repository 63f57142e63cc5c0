// skilltrainer-cli train | history: trainee sessions on a (simulated) device, stored in a
// workspace as they happen (core/trainee_store.h), and the scores of every stored trial.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/cli/trainee_cli.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/pid.h"
#include "core/skill_lookup.h"
#include "core/trainee_history.h"
#include "core/trainee_store.h"
#include "devices/device_factory.h"
#include "devices/session_runner.h"

namespace hst::cli {

std::string DefaultWorkspace() {
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) return std::string(xdg) + "/skilltrainer";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.local/share/skilltrainer";
  return "skilltrainer-workspace";
}

core::PidGains PidPreset(const std::string& name) {
  if (name == "default") return core::DefaultGuidancePidGains();
  if (name == "paper") return core::PaperPidGains();
  if (name == "paper-literal") return core::PaperPidGainsLiteralSi();
  UsageError("--gains", "unknown preset '" + name + "' (default, paper, paper-literal)");
}

bool IsVirtualTimeDevice(const std::string& spec) { return spec.rfind("sim", 0) == 0 || spec.rfind("replay:", 0) == 0; }

Json TrialJson(const core::TrialRecord& t) {
  const core::TrialScore& s = t.score;
  return {{"trial", t.index + 1},
          {"loglik", s.loglik},
          {"loglik_mean", s.loglik_mean},
          {"expected_loglik_mean", t.expected_loglik_mean ? Json(*t.expected_loglik_mean) : Json(nullptr)},
          {"rmse", s.rmse},
          {"dtw", s.dtw},
          {"duration", s.duration},
          {"duration_error", s.duration_error ? Json(*s.duration_error) : Json(nullptr)},
          {"gain", t.gain},
          {"assist", t.assist},
          {"guidance_error_m", t.guidance_error_m ? Json(*t.guidance_error_m) : Json(nullptr)},
          {"samples", t.samples},
          {"samples_file", t.samples_file}};
}

namespace {

struct TrainArgs {
  std::string workspace = DefaultWorkspace();
  std::string trainee, skill, condition, phase;
  int trials = 5;
  std::string device = "sim:novice:average";
  std::string schedule = "constant";
  double gain = 1.0;
  double fade_to = 0.2;
  std::string gains = "default";
  double countdown_s = 3.0;
  double time_scale = 1.0;
  std::uint64_t seed = 1;
  bool resume = false;
  bool json = false;
};

std::string TrialLine(const core::TrialRecord& t) {
  const core::TrialScore& s = t.score;
  std::string line = "trial " + std::to_string(t.index + 1) + ": log-likelihood " + Fixed(s.loglik_mean, 3);
  if (t.expected_loglik_mean) line += " (teacher " + Fixed(*t.expected_loglik_mean, 3) + ")";
  line += "  rmse " + Fixed(1e3 * s.rmse, 2) + " mm  dtw " + Fixed(1e3 * s.dtw, 2) + " mm  duration " + Fixed(s.duration, 2) + " s";
  if (s.duration_error) line += " (" + std::string(*s.duration_error >= 0 ? "+" : "") + Fixed(*s.duration_error, 2) + ")";
  if (t.gain > 0) line += "  gain " + Fixed(t.gain, 2) + (t.assist ? " as-needed" : "");
  return line;
}

void RunTrain(const TrainArgs& a) {
  core::SessionPlan plan;
  plan.skill = a.skill;
  plan.condition = core::ParseSessionCondition(a.condition);
  plan.phase = core::ParseSessionPhase(a.phase);
  plan.trials = a.trials;
  plan.device = a.device;
  plan.schedule.kind = core::ParseScheduleKind(a.schedule);
  plan.schedule.gain = a.gain;
  plan.schedule.fading = {a.gain, a.fade_to, a.trials};
  // both names before anything is created from either
  core::ValidateName(a.trainee, "trainee");
  core::ValidateName(a.skill, "skill");

  core::TraineeStore store(a.workspace);
  store.EnsureTrainee(a.trainee);
  core::SessionRecord session;
  core::SkillModel model;
  std::string note;
  const std::string resumable = a.resume ? store.FindResumable(a.trainee, plan) : std::string();
  if (!resumable.empty()) {
    session = store.LoadSession(a.trainee, resumable);
    model = store.LoadSessionModel(a.trainee, resumable);
    note = "resuming session " + session.id + " at trial " + std::to_string(session.next_trial() + 1) + " of " +
           std::to_string(session.plan.trials);
    plan = session.plan;
  } else {
    const core::LocatedSkill skill = core::LocateSkill(a.workspace, a.skill, std::string(HST_ASSETS_DIR) + "/skills");
    model = skill.model;
    note = skill.note;
  }

  dev::DeviceFactoryOptions factory;
  factory.assets_dir = HST_ASSETS_DIR;
  factory.seed = a.seed;
  // the device string is checked before a new session is stored, so a typo leaves no empty session behind
  std::unique_ptr<dev::HapticDevice> device = dev::MakeDevice(plan.device, factory);
  if (resumable.empty()) session = store.CreateSession(a.trainee, plan, model);
  for (const std::string& p : session.problems) std::fprintf(stderr, "warning: %s\n", p.c_str());
  std::string error;
  if (!device->Open(&error)) throw std::runtime_error("cannot open device '" + plan.device + "': " + error);

  dev::SessionRunnerOptions options;
  options.virtual_time = IsVirtualTimeDevice(plan.device);
  options.guidance.gains = PidPreset(a.gains);
  options.guidance.time_scale = a.time_scale;
  options.countdown_s = a.countdown_s;
  dev::SessionRunner runner(*device, model, options);

  if (!a.json) {
    std::printf("%s: %s session %s of '%s' (%s), %d trials on %s%s\n", a.trainee.c_str(),
                core::SessionPhaseName(plan.phase), session.id.c_str(), plan.skill.c_str(),
                core::SessionConditionName(plan.condition), plan.trials, plan.device.c_str(),
                options.virtual_time ? " (virtual time)" : "");
    if (!note.empty()) std::printf("note: %s\n", note.c_str());
    if (!options.virtual_time && plan.phase == core::SessionPhase::kPlayback)
      std::printf("hold the grip's centre button while you perform the skill, release it at the end\n");
    std::fflush(stdout);
  }
  Progress progress("train");
  const std::string failure = dev::RunStoredSession(
      store, &session, runner,
      [&](const core::TrialRecord& t) {
        if (!a.json) {
          std::printf("%s\n", TrialLine(t).c_str());
          std::fflush(stdout);
        }
        return true;
      },
      [&](const dev::TrialProgress& p) {
        if (progress.active()) {
          std::string text = std::string("trial ") + std::to_string(session.next_trial() + 1) + ": " + dev::TrialStageName(p.stage);
          if (p.stage == dev::TrialStage::kCountdown) text += " " + Fixed(p.countdown_left_s, 0);
          progress.Show(text);
        }
        return true;
      });
  device->Close();

  if (a.json) {
    Json trials = Json::array();
    for (const auto& t : session.trials) trials.push_back(TrialJson(t));
    PrintJson({{"trainee", a.trainee},
               {"session", session.id},
               {"folder", store.SessionDir(a.trainee, session.id)},
               {"skill", plan.skill},
               {"condition", core::SessionConditionName(plan.condition)},
               {"phase", core::SessionPhaseName(plan.phase)},
               {"device", plan.device},
               {"trials_planned", plan.trials},
               {"complete", session.complete},
               {"note", note},
               {"error", failure},
               {"trials", trials}});
  } else if (session.complete) {
    std::printf("session complete: %s\n", store.SessionDir(a.trainee, session.id).c_str());
  }
  if (!failure.empty())
    throw std::runtime_error(failure + " (the stored trials are kept; `train ... --resume` continues the session)");
}

struct HistoryArgs {
  std::string workspace = DefaultWorkspace();
  std::string trainee, skill, csv;
  bool json = false;
};

void RunHistory(const HistoryArgs& a) {
  core::TraineeStore store(a.workspace);
  if (!store.HasTrainee(a.trainee)) {
    std::string known;
    for (const auto& n : store.TraineeNames()) known += (known.empty() ? "" : ", ") + n;
    throw core::InputError("no trainee '" + a.trainee + "' in " + a.workspace + "/trainees" +
                           (known.empty() ? "" : " (trainees: " + known + ")"));
  }
  const core::TraineeHistory h = core::LoadTraineeHistory(store, a.trainee, a.skill);
  for (const auto& p : h.problems) std::fprintf(stderr, "warning: %s\n", p.c_str());
  if (!a.csv.empty()) core::WriteFileAtomic(a.csv, core::HistoryCsv(h));
  const std::vector<core::ConditionComparison> comparisons = core::CompareConditions(h);
  if (a.json) {
    Json rows = Json::array();
    for (const auto& r : h.rows) {
      Json j = TrialJson(r.trial);
      j["session"] = r.session;
      j["skill"] = r.skill;
      j["condition"] = core::SessionConditionName(r.condition);
      j["phase"] = core::SessionPhaseName(r.phase);
      j["started_utc"] = r.started_utc;
      rows.push_back(j);
    }
    Json cmp = Json::array();
    for (const auto& c : comparisons)
      cmp.push_back({{"skill", c.skill},
                     {"phase", core::SessionPhaseName(c.phase)},
                     {"eyes_open_mean", c.eyes_open_mean},
                     {"eyes_closed_mean", c.eyes_closed_mean},
                     {"eyes_open_trials", c.eyes_open_trials},
                     {"eyes_closed_trials", c.eyes_closed_trials},
                     {"relative_difference", c.relative_difference}});
    PrintJson({{"trainee", a.trainee}, {"trials", rows}, {"comparisons", cmp}, {"problems", h.problems}});
    return;
  }
  std::printf("%s: %zu stored trials%s\n", a.trainee.c_str(), h.rows.size(), a.skill.empty() ? "" : (" of '" + a.skill + "'").c_str());
  std::string last;
  for (const auto& r : h.rows) {
    if (r.session != last) {
      std::printf("session %s (%s, %s, %s)\n", r.session.c_str(), r.skill.c_str(), core::SessionPhaseName(r.phase),
                  core::SessionConditionName(r.condition));
      last = r.session;
    }
    std::printf("  %s\n", TrialLine(r.trial).c_str());
  }
  for (const auto& c : comparisons)
    std::printf("%s, %s: eyes-open mean %s (%d trials) vs eyes-closed %s (%d): eyes-open %s%% %s\n", c.skill.c_str(),
                core::SessionPhaseName(c.phase), Fixed(c.eyes_open_mean, 3).c_str(), c.eyes_open_trials,
                Fixed(c.eyes_closed_mean, 3).c_str(), c.eyes_closed_trials, Fixed(100 * std::abs(c.relative_difference), 1).c_str(),
                c.relative_difference >= 0 ? "better" : "worse");
  if (!a.csv.empty()) std::printf("wrote %s\n", a.csv.c_str());
}

}  // namespace

void RegisterTraineeCommands(CLI::App& app) {
  auto t = std::make_shared<TrainArgs>();
  CLI::App* train = app.add_subcommand("train", "run a trainee session (guided training or unguided playback) and score each trial");
  train->add_option("--workspace", t->workspace, "workspace folder (skills/, trainees/)")->capture_default_str();
  train->add_option("--trainee", t->trainee, "trainee name (created when new)")->required();
  train->add_option("--skill", t->skill, "skill name (the workspace's skills/<name>, or a bundled example)")->required();
  train->add_option("--condition", t->condition, "eyes-open or eyes-closed")
      ->required()
      ->check(CLI::IsMember({"eyes-open", "eyes-closed"}));
  train->add_option("--phase", t->phase, "training (guided) or playback (unguided)")
      ->required()
      ->check(CLI::IsMember({"training", "playback"}));
  train->add_option("--trials", t->trials, "trials in the session")->check(CLI::Range(1, 1000))->capture_default_str();
  train->add_option("--device", t->device, "device string (see `devices`); sim:novice:<profile>[:<seed>] is a scripted trainee")
      ->capture_default_str();
  train->add_option("--schedule", t->schedule, "training guidance: constant, fading or assist-as-needed")
      ->check(CLI::IsMember({"constant", "fading", "assist-as-needed"}))
      ->capture_default_str();
  train->add_option("--gain", t->gain, "force multiplier (fading: of the first trial)")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  train->add_option("--fade-to", t->fade_to, "fading: the last trial's force multiplier")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  train->add_option("--gains", t->gains, "PID preset: default, paper, paper-literal")
      ->check(CLI::IsMember({"default", "paper", "paper-literal"}))
      ->capture_default_str();
  train->add_option("--countdown", t->countdown_s, "seconds at the start before each movement")->check(CLI::Range(0.0, 60.0))->capture_default_str();
  train->add_option("--time-scale", t->time_scale, "guided movement duration multiplier (2 = half speed)")
      ->check(CLI::Range(0.25, 10.0))
      ->capture_default_str();
  train->add_option("--seed", t->seed, "simulated devices' seed when the device string has none")->capture_default_str();
  train->add_flag("--resume", t->resume, "continue the newest unfinished session with this skill, condition and phase");
  train->add_flag("--json", t->json, "print one JSON object (the session and an object per trial)");
  train->callback([t] { RunTrain(*t); });

  auto h = std::make_shared<HistoryArgs>();
  CLI::App* history = app.add_subcommand("history", "a trainee's stored trials per session, eyes-open vs eyes-closed, CSV export");
  history->add_option("--workspace", h->workspace, "workspace folder")->capture_default_str();
  history->add_option("--trainee", h->trainee, "trainee name")->required();
  history->add_option("--skill", h->skill, "only this skill");
  history->add_option("--csv", h->csv, "export every trial as CSV to this file");
  history->add_flag("--json", h->json, "print one JSON object");
  history->callback([h] { RunHistory(*h); });
}

}  // namespace hst::cli
