// Crash consistency: SIGKILL at random (seeded, logged) moments while the program records a
// demonstration in real time, saves a model over an existing model.json again and again, and
// writes a trainee session; after every kill each file must be the old or the new complete
// version, the recording must have lost at most 100 ms, and the workspace and the trainee history
// must load without problems. Then the session is resumed to its end.
//
// One kill round is a process group of two children killed together after a seeded random delay:
//   - the helper, forked, runs at the same time
//       the recorder: a real-time servo loop on the simulated Falcon held by the scripted expert,
//       recording to the workspace's next demos/demo_NN.csv (as the teacher panel does), files of
//       100..400 ms one after another, reporting each start (CLOCK_MONOTONIC of its t = 0) and
//       each publication through a pipe;
//       model saves: Workspace::SaveModel of version k, k+1, ... over skills/<s>/model.json;
//   - the trainer runs a session on a simulated novice in virtual time against that same
//     model.json, resuming the unfinished one: every fourth round `skilltrainer-cli train
//     --resume` (exec'd; it takes about a second to start), the others a forked process doing
//     what that command does (TraineeStore, LocateSkill, SessionRunner, RunStoredSession), so
//     most kills land in trials rather than in the CLI's start-up.
// HST_CRASH_SEED and HST_CRASH_KILLS override the seed and the number of kills.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <thread>

#include "core/atomic_file.h"
#include "core/model_io.h"
#include "core/skill_lookup.h"
#include "core/trainee_history.h"
#include "core/trainee_store.h"
#include "core/workspace.h"
#include "devices/device_factory.h"
#include "devices/recorder.h"
#include "devices/servo_loop.h"
#include "devices/session_runner.h"
#include "tests/crash/crash_test_support.h"
#include "tests/devices/recording_test_support.h"

namespace hst::crash_test {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSkill = "crash-skill";
constexpr const char* kTrainee = "kay";
constexpr int kTrialsPerSession = 20;

enum ReportKind : std::int32_t {
  kRecordingStarted = 1,    // index NN of demo_NN, value CLOCK_MONOTONIC ns of its t = 0
  kRecordingPublished = 2,  // index NN
  kModelSaving = 3,         // index k
  kModelSaved = 4,          // index k
};

std::uint64_t EnvNumber(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

int DemoNumberOf(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  return std::atoi(stem.c_str() + 5);  // "demo_NN"
}

// --- the helper (a forked child; it never returns) ------------------------------------------------

void SaveModelsForever(const core::Workspace& ws, const core::SkillModel& base, int first_k, int fd) {
  for (int k = first_k;; ++k) {
    SendReport(fd, kModelSaving, k);
    ws.SaveModel(kSkill, ModelVersion(base, k));
    SendReport(fd, kModelSaved, k);
  }
}

[[noreturn]] void HelperMain(const std::string& root, const core::SkillModel& base, int first_k, std::uint64_t seed,
                             int fd) {
  try {
    const core::Workspace ws(root);
    std::thread saver(SaveModelsForever, std::cref(ws), std::cref(base), first_k, fd);
    saver.detach();

    dev::DeviceFactoryOptions factory;
    factory.assets_dir = HST_ASSETS_DIR;
    factory.seed = seed;
    factory.performances = 2;
    std::unique_ptr<dev::HapticDevice> device = dev::MakeDevice("sim:expert:pull-left-right-forward", factory);
    std::string error;
    if (!device->Open(&error)) std::_Exit(20);
    dev::Recorder recorder;  // with its writer thread, as in the app
    dev::ServoConfig config;
    config.safety.max_lateness_s = 0.5;  // a loaded machine must not turn this into a fault test
    dev::ServoLoop loop(*device, config);
    loop.AttachRecorder(&recorder);
    if (!loop.Start(&error)) std::_Exit(21);
    dev::OperatorCommand perform;
    perform.type = dev::OperatorCommandType::kPerform;
    loop.Send(dev::ServoCommand::Operator(perform));

    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> length_ms(100, 400);
    std::vector<dev::ServoSnapshot> snapshots;
    const std::int64_t give_up_ns = MonotonicNs() + 30'000'000'000;  // a helper nobody killed ends itself
    for (int files = 0; MonotonicNs() < give_up_ns; ++files) {
      const std::string path = ws.NextDemoPath(kSkill);
      recorder.StartFile(path);
      // the first snapshot that records is the row with t = 0 (Stop before made the loop see "not recording")
      double t0 = -1.0;
      while (t0 < 0 && MonotonicNs() < give_up_ns) {
        snapshots.clear();
        loop.DrainSnapshots(&snapshots);
        for (const dev::ServoSnapshot& s : snapshots)
          if (s.recording) {
            t0 = s.t_s;
            break;
          }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      SendReport(fd, kRecordingStarted, DemoNumberOf(path), loop.start_time_ns() + static_cast<std::int64_t>(t0 * 1e9));
      const std::int64_t stop_ns = MonotonicNs() + static_cast<std::int64_t>(length_ms(rng)) * 1000000;
      while (MonotonicNs() < stop_ns) {
        snapshots.clear();
        loop.DrainSnapshots(&snapshots);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      recorder.Stop();
      while (recorder.counters().files_completed + recorder.counters().files_failed <= files) {
        snapshots.clear();
        loop.DrainSnapshots(&snapshots);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      if (!recorder.TakeError().empty()) std::_Exit(22);
      // the loop must see "not recording" before the next start, so that start has its own t = 0
      for (bool idle = false; !idle;) {
        snapshots.clear();
        loop.DrainSnapshots(&snapshots);
        idle = !snapshots.empty() && !snapshots.back().recording;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      SendReport(fd, kRecordingPublished, DemoNumberOf(path));
    }
  } catch (...) {
    std::_Exit(23);
  }
  std::_Exit(24);
}

// what `skilltrainer-cli train --resume` does (app/cli/trainee_commands.cpp), in a forked child
[[noreturn]] void TrainerMain(const std::string& root, const core::SessionPlan& plan, std::uint64_t seed) {
  try {
    core::TraineeStore store(root);
    store.EnsureTrainee(kTrainee);
    core::SessionRecord session;
    core::SkillModel model;
    const std::string resumable = store.FindResumable(kTrainee, plan);
    if (!resumable.empty()) {
      session = store.LoadSession(kTrainee, resumable);
      model = store.LoadSessionModel(kTrainee, resumable);
    } else {
      model = core::LocateSkill(root, plan.skill).model;
      session = store.CreateSession(kTrainee, plan, model);
    }
    dev::DeviceFactoryOptions factory;
    factory.assets_dir = HST_ASSETS_DIR;
    factory.seed = seed;
    std::unique_ptr<dev::HapticDevice> device = dev::MakeDevice(plan.device, factory);
    std::string error;
    if (!device->Open(&error)) std::_Exit(30);
    dev::SessionRunnerOptions options;
    options.virtual_time = true;
    options.countdown_s = 0.0;
    dev::SessionRunner runner(*device, model, options);
    const std::string failure = dev::RunStoredSession(store, &session, runner);
    std::_Exit(failure.empty() ? 0 : 31);
  } catch (...) {
    std::_Exit(32);
  }
}

// --- what the parent knows between rounds ---------------------------------------------------------

struct KnownState {
  int model_version = 0;                       // the newest model version known to be saved
  std::map<int, std::uintmax_t> partial_sizes; // interrupted recordings of earlier rounds: NN -> bytes
  std::set<int> published;                     // demos published (NN)
  std::map<std::string, int> session_trials;   // trials stored per session id
};

// --- the test --------------------------------------------------------------------------------------

class CrashConsistency : public ::testing::Test {
 protected:
  void SetUp() override {
    // the base model: the bundled skill fitted with the paper's settings
    base_ = core::LocateSkill((scratch_ / "none").c_str(), "pull-left-right-forward",
                              std::string(HST_ASSETS_DIR) + "/skills")
                .model;
    root_ = scratch_ / "ws";
    ws_ = std::make_unique<core::Workspace>(root_);
    ws_->CreateSkill(kSkill);
    ws_->SaveModel(kSkill, ModelVersion(base_, 0));
  }

  core::SessionPlan Plan() const {
    core::SessionPlan plan;
    plan.skill = kSkill;
    plan.condition = core::SessionCondition::kEyesOpen;
    plan.phase = core::SessionPhase::kTraining;
    plan.trials = kTrialsPerSession;
    plan.device = "sim:novice:average";
    return plan;
  }

  std::vector<std::string> TrainArgs(bool json) const {
    std::vector<std::string> args{"train", "--workspace", root_, "--trainee", kTrainee, "--skill", kSkill,
                                  "--condition", "eyes-open", "--phase", "training", "--trials",
                                  std::to_string(kTrialsPerSession), "--device", "sim:novice:average", "--countdown",
                                  "0", "--resume"};
    if (json) args.push_back("--json");
    return args;
  }

  Scratch scratch_{"crash_kill"};
  core::SkillModel base_;
  std::string root_;
  std::unique_ptr<core::Workspace> ws_;
};

TEST_F(CrashConsistency, RandomKillsLeaveOldOrNewFilesAndLoseAtMost100msOfRecording) {
  const std::uint64_t seed = EnvNumber("HST_CRASH_SEED", 20261214);
  const int kills = static_cast<int>(EnvNumber("HST_CRASH_KILLS", 32));
  std::printf("crash consistency: seed %llu, %d kills (HST_CRASH_SEED, HST_CRASH_KILLS)\n",
              static_cast<unsigned long long>(seed), kills);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> kill_after_ms(0, 700);
  // the CLI takes about a second to start on a loaded machine: two of its rounds in three count
  // from its first line, one in three from its start
  std::uniform_int_distribution<int> startup_ms(600, 1500);
  std::uniform_int_distribution<int> which(0, 2);

  const fs::path skill_dir = fs::path(root_) / "skills" / kSkill;
  const fs::path demos_dir = skill_dir / "demos";
  const std::string model_path = ws_->ModelPath(kSkill);
  core::TraineeStore store(root_);
  KnownState known;
  int old_model_seen = 0, new_model_seen = 0, interrupted_recordings = 0, states_checked = 0;
  int temps_seen = 0;
  double worst_loss_ms = 0.0, loss_sum_ms = 0.0;

  for (int round = 0; round < kills; ++round) {
    SCOPED_TRACE("round " + std::to_string(round) + " of seed " + std::to_string(seed));
    int fds[2];
    ASSERT_EQ(::pipe2(fds, O_CLOEXEC), 0);
    std::fflush(nullptr);
    const pid_t helper = ::fork();
    ASSERT_GE(helper, 0);
    if (helper == 0) {
      ::setpgid(0, 0);
      ::close(fds[0]);
      HelperMain(root_, base_, known.model_version + 1, seed + static_cast<std::uint64_t>(round), fds[1]);
    }
    ::setpgid(helper, helper);
    ::close(fds[1]);
    const std::string train_out = scratch_ / ".train_out";
    const bool cli = round % 4 == 3;
    const std::int64_t spawn_ns = MonotonicNs();
    pid_t trainer = -1;
    if (cli) {
      trainer = SpawnCli(TrainArgs(false), train_out, scratch_ / ".train_err", helper,
                         [] { ::setpriority(PRIO_PROCESS, 0, 5); });
    } else {
      trainer = ::fork();
      if (trainer == 0) {
        ::setpgid(0, helper);
        ::setpriority(PRIO_PROCESS, 0, 5);  // the recorder's writer comes first on a loaded machine
        TrainerMain(root_, Plan(), seed + static_cast<std::uint64_t>(round));
      }
      if (trainer > 0) ::setpgid(trainer, helper);
    }
    ASSERT_GT(trainer, 0);

    std::vector<Report> reports = ReadReports(fds[0], kRecordingStarted);
    const char* counted_from = "the first recording";
    int delay_ms = kill_after_ms(rng);
    if (cli && which(rng) != 0) {
      // from the CLI's first line (printed once its session exists): kills land in trials
      counted_from = "the CLI's first line";
      for (int i = 0; i < 5000 && ReadWhole(train_out).find('\n') == std::string::npos; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    } else if (cli) {
      // from the CLI's start: kills land in start-up, resume and session creation
      counted_from = "the CLI's start";
      delay_ms = startup_ms(rng);
      std::this_thread::sleep_until(std::chrono::steady_clock::time_point(std::chrono::nanoseconds(spawn_ns)) +
                                    std::chrono::milliseconds(delay_ms));
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    }
    const std::int64_t kill_ns = MonotonicNs();
    ASSERT_EQ(::kill(-helper, SIGKILL), 0);
    const ChildEnd helper_end = Wait(helper), trainer_end = Wait(trainer);
    const std::vector<Report> rest = ReadReports(fds[0]);
    ::close(fds[0]);
    reports.insert(reports.end(), rest.begin(), rest.end());
    ASSERT_EQ(helper_end.signal, SIGKILL) << "the helper ended by itself with " << helper_end.exit_code;
    const std::string train_err = ReadWhole(scratch_ / ".train_err");
    // the trainer may have finished its session before the kill; it must not have failed
    ASSERT_TRUE(trainer_end.signal == SIGKILL || trainer_end.exit_code == 0)
        << (cli ? "the CLI: " + train_err : "the trainer ended with " + std::to_string(trainer_end.exit_code));

    // -- model.json: the last version saved or the one being saved, complete --------------------
    int saved = known.model_version, saving = known.model_version;
    for (const Report& r : reports) {
      if (r.kind == kModelSaved) saved = r.index;
      if (r.kind == kModelSaving) saving = r.index;
    }
    const std::string bytes = core::ReadFileLimited(model_path, 64u << 20);
    const bool is_old = bytes == core::SkillModelToJson(ModelVersion(base_, saved));
    const bool is_new = saving != saved && bytes == core::SkillModelToJson(ModelVersion(base_, saving));
    ASSERT_TRUE(is_old || is_new) << "model.json is neither version " << saved << " nor " << saving << " ("
                                  << bytes.size() << " bytes)";
    ASSERT_NO_THROW(core::LoadSkillModel(model_path));
    (is_new ? new_model_seen : old_model_seen)++;
    known.model_version = is_new ? saving : saved;
    ++states_checked;
    // temporary files are never data: any left are the killed helper's (earlier ones were cleaned)
    for (const std::string& name : FilesWhere(skill_dir, [](const std::string& n) { return EndsWith(n, ".tmp"); })) {
      ++temps_seen;
      EXPECT_NE(name.find("." + std::to_string(helper) + "."), std::string::npos)
          << name << ": a temporary file of an earlier round was not cleaned up";
    }

    // -- the recording: published files complete, the one cut off readable and short of <= 100 ms --
    int started = -1;
    std::int64_t t0_ns = 0;
    for (const Report& r : reports) {
      if (r.kind == kRecordingStarted) started = r.index, t0_ns = r.value;
      if (r.kind == kRecordingPublished) known.published.insert(r.index);
    }
    ASSERT_GE(started, 1);
    for (int nn : known.published) {
      const std::string path = ws_->DemosDir(kSkill) + "/demo_" + (nn < 10 ? "0" : "") + std::to_string(nn) + ".csv";
      const dev::testing::RecordingFile file = dev::testing::ReadRecording(path);
      ASSERT_TRUE(file.ok) << path << ": " << file.error;
      ASSERT_FALSE(fs::exists(path + ".partial")) << path;
    }
    const std::string current =
        ws_->DemosDir(kSkill) + "/demo_" + (started < 10 ? "0" : "") + std::to_string(started) + ".csv";
    const double elapsed_s = static_cast<double>(kill_ns - t0_ns) * 1e-9;
    if (!known.published.count(started)) {
      if (fs::exists(current)) {
        // killed after the rename, before the report: published and complete
        ASSERT_FALSE(fs::exists(current + ".partial"));
        ASSERT_TRUE(dev::testing::ReadRecording(current).ok) << current;
        known.published.insert(started);
      } else if (fs::exists(current + ".partial")) {
        const dev::testing::RecordingFile file = dev::testing::ReadRecording(current + ".partial");
        ASSERT_TRUE(file.ok) << current << ".partial: " << file.error;
        // with no row yet the recording began less than one flush before the kill
        const double lost_s = elapsed_s - std::max(0.0, file.last_t());
        EXPECT_LE(lost_s, 0.100) << "killed " << elapsed_s << " s into " << current << ", last row at "
                                 << file.last_t() << " s";
        EXPECT_GE(lost_s, -0.002) << "rows from after the kill?";
        worst_loss_ms = std::max(worst_loss_ms, 1e3 * lost_s);
        loss_sum_ms += 1e3 * lost_s;
        ++interrupted_recordings;
        known.partial_sizes[started] = fs::file_size(current + ".partial");
      } else {
        // the writer had not opened the file yet
        EXPECT_LE(elapsed_s, 0.100) << current << ": no file " << elapsed_s << " s after the recording began";
      }
    }
    // killed after the next file was opened but before its start was reported: it holds a few ms at most
    for (const std::string& name :
         FilesWhere(demos_dir, [](const std::string& n) { return EndsWith(n, ".csv.partial"); })) {
      const int nn = std::atoi(name.c_str() + 5);
      if (nn == started || known.partial_sizes.count(nn)) continue;
      EXPECT_EQ(nn, started + 1) << name << ": an interrupted recording nobody started";
      const dev::testing::RecordingFile file = dev::testing::ReadRecording((demos_dir / name).string());
      EXPECT_TRUE(file.ok) << name << ": " << file.error;
      EXPECT_LE(file.last_t(), 0.1) << name;
      known.partial_sizes[nn] = fs::file_size(demos_dir / name);
    }
    // interrupted recordings of earlier rounds are never overwritten by later ones
    for (const auto& [nn, size] : known.partial_sizes) {
      const std::string path = ws_->DemosDir(kSkill) + "/demo_" + (nn < 10 ? "0" : "") + std::to_string(nn) + ".csv.partial";
      ASSERT_TRUE(fs::exists(path)) << path << " disappeared";
      EXPECT_EQ(fs::file_size(path), size) << path << " was changed by a later recording";
    }
    ++states_checked;

    // -- the workspace loads without problems; demos are the published recordings -----------------
    const core::SkillContents skill = ws_->LoadSkill(kSkill);
    EXPECT_TRUE(skill.problems.empty()) << skill.problems.front();
    ASSERT_TRUE(skill.model.has_value());
    EXPECT_EQ(skill.files.size(), known.published.size());
    EXPECT_EQ(skill.interrupted.size(), known.partial_sizes.size());
    ++states_checked;

    // -- the trainee history: loads without problems, no stored trial lost, every trial readable ---
    std::vector<std::string> problems;
    const std::vector<core::SessionSummary> sessions = store.ListSessions(kTrainee, &problems);
    const core::TraineeHistory history = core::LoadTraineeHistory(store, kTrainee);
    problems.insert(problems.end(), history.problems.begin(), history.problems.end());
    EXPECT_TRUE(problems.empty()) << problems.front();
    for (const core::SessionSummary& summary : sessions) {
      const core::SessionRecord s = store.LoadSession(kTrainee, summary.id);
      EXPECT_TRUE(s.problems.empty()) << s.problems.front();
      for (std::size_t i = 0; i < s.trials.size(); ++i) {
        ASSERT_EQ(s.trials[i].index, static_cast<int>(i)) << summary.id << ": trials not contiguous";
        const core::Demonstration d = store.LoadTrialTrajectory(kTrainee, summary.id, s.trials[i]);
        EXPECT_EQ(d.samples(), s.trials[i].samples) << summary.id << " trial " << i + 1;
      }
      EXPECT_NO_THROW(store.LoadSessionModel(kTrainee, summary.id));
      const auto before = known.session_trials.find(summary.id);
      if (before != known.session_trials.end()) {
        EXPECT_GE(static_cast<int>(s.trials.size()), before->second) << summary.id << " lost trials";
        // the resumed session continued where it was (it was not replaced by a new one)
      }
      known.session_trials[summary.id] = static_cast<int>(s.trials.size());
    }
    // at most one session is unfinished: every round resumed it instead of starting another
    int unfinished = 0;
    for (const core::SessionSummary& summary : sessions) unfinished += summary.complete ? 0 : 1;
    EXPECT_LE(unfinished, 1);
    ++states_checked;

    std::printf("round %2d: kill %4d ms after %s: model v%d (%s), %s, %zu sessions, %zu trials\n", round, delay_ms,
                counted_from,
                known.model_version, is_new ? "new" : "old",
                fs::exists(current + ".partial") && !known.published.count(started)
                    ? ("demo_" + std::to_string(started) + " cut " +
                       std::to_string(static_cast<int>(1e3 * elapsed_s)) + " ms in")
                          .c_str()
                    : "no recording cut",
                sessions.size(), history.rows.size());
    if (HasFatalFailure()) return;
  }

  // -- afterwards: the session resumes and completes; the next save cleans every stale temp file ----
  const CliRun resumed = RunCli(TrainArgs(true), scratch_.path().string());
  ASSERT_EQ(resumed.end.exit_code, 0) << resumed.err;
  const nlohmann::json j = nlohmann::json::parse(resumed.out);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["trials"].size(), static_cast<std::size_t>(kTrialsPerSession));
  for (std::size_t i = 0; i < j["trials"].size(); ++i) EXPECT_EQ(j["trials"][i]["trial"].get<int>(), static_cast<int>(i) + 1);
  const auto it = known.session_trials.find(j["session"].get<std::string>());
  if (it != known.session_trials.end() && it->second < kTrialsPerSession) {
    EXPECT_EQ(j["note"].get<std::string>().rfind("resuming session", 0), 0u) << resumed.out;
  }
  ws_->SaveModel(kSkill, ModelVersion(base_, known.model_version + 1));
  EXPECT_TRUE(FilesWhere(skill_dir, [](const std::string& n) { return EndsWith(n, ".tmp"); }).empty());
  const core::TraineeHistory history = core::LoadTraineeHistory(store, kTrainee);
  EXPECT_TRUE(history.problems.empty());

  std::printf(
      "crash consistency: %d kills, %d states checked; model.json old %d / new %d times (never torn), %d "
      "temporary files left by kills (all ignored, cleaned by the next save); %d recordings cut: worst loss %.1f ms, "
      "mean %.1f ms; %zu sessions, %zu stored trials, all readable\n",
      kills, states_checked, old_model_seen, new_model_seen, temps_seen, interrupted_recordings, worst_loss_ms,
      interrupted_recordings ? loss_sum_ms / interrupted_recordings : 0.0, known.session_trials.size(),
      history.rows.size());
  RecordProperty("kills", kills);
  RecordProperty("worst_recording_loss_ms", std::to_string(worst_loss_ms));
}

}  // namespace
}  // namespace hst::crash_test
