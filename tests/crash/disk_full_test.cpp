// Disk full, file-size limit, read-only folder, a file where a folder should be: every write the
// program makes (atomic files, the recorder, model saves, trainee sessions, CSV export) fails with
// a message naming the file and the cause, keeps the data that was there, and leaves no partial
// file in place of the target; the CLI exits non-zero with the message.
//
// We run as root, so permissions stop nothing. Instead: a small tmpfs (ENOSPC) and a read-only
// bind mount (EROFS), both inside a private mount namespace of this test process (they vanish
// with it; the tests skip when namespaces are not allowed), RLIMIT_FSIZE with SIGXFSZ ignored
// (EFBIG), /dev/full behind stdout (ENOSPC), and a plain file in a folder's place (ENOTDIR).
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/stat.h>

#include <cmath>
#include <csignal>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/trainee_history.h"
#include "core/trainee_store.h"
#include "core/workspace.h"
#include "devices/recorder.h"
#include "tests/crash/crash_test_support.h"
#include "tests/devices/recording_test_support.h"

#include <nlohmann/json.hpp>

namespace hst::crash_test {
namespace {

namespace fs = std::filesystem;

const std::string kDemos = std::string(HST_ASSETS_DIR) + "/skills/pull-left-right-forward/demos.csv";

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// every file under `dir` whose name marks it as a temporary or partial file
std::vector<std::string> LeftoverFiles(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (EndsWith(name, ".tmp")) found.push_back(it->path().string());
  }
  return found;
}

// in the child before exec: a file-size limit whose signal is ignored, so writes fail with EFBIG
ChildSetup FileSizeLimit(rlim_t bytes) {
  return [bytes] {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit{bytes, bytes};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) std::_Exit(126);
  };
}

class DiskFull : public ::testing::Test {
 protected:
  // a private mount namespace for this process (gtest runs each test in its own process under
  // ctest, and the namespace ends with it); false when the system does not allow it
  bool PrivateMounts() {
    if (::unshare(CLONE_NEWNS) != 0) return false;
    return ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) == 0;
  }
  // a tmpfs of `bytes` at `dir` (created), unmounted in TearDown
  void SmallDisk(const fs::path& dir, std::size_t bytes) {
    fs::create_directories(dir);
    const std::string options = "size=" + std::to_string(bytes);
    ASSERT_EQ(::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()), 0) << std::strerror(errno);
    mounts_.push_back(dir);
  }
  // `dir` itself, read-only
  void ReadOnly(const fs::path& dir) {
    ASSERT_EQ(::mount(dir.c_str(), dir.c_str(), nullptr, MS_BIND, nullptr), 0) << std::strerror(errno);
    mounts_.push_back(dir);
    ASSERT_EQ(::mount(nullptr, dir.c_str(), nullptr, MS_BIND | MS_REMOUNT | MS_RDONLY, nullptr), 0)
        << std::strerror(errno);
  }
  // fill the disk at `dir` up to `leave` free bytes
  void Fill(const fs::path& dir, std::size_t leave) {
    const std::string filler = (dir / "filler").string();
    std::FILE* f = std::fopen(filler.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    const std::string block(4096, 'x');
    while (std::fwrite(block.data(), 1, block.size(), f) == block.size()) {
    }
    std::fclose(f);
    // give back `leave` bytes (whole pages: tmpfs counts pages)
    const auto size = fs::file_size(filler);
    fs::resize_file(filler, size > leave ? size - leave : 0);
  }
  void TearDown() override {
    for (auto it = mounts_.rbegin(); it != mounts_.rend(); ++it) ::umount2(it->c_str(), MNT_DETACH);
  }
  std::vector<std::string> Train(const std::string& ws, const std::string& extra = "") const {
    std::vector<std::string> args{"train", "--workspace", ws, "--trainee", "dee", "--skill", "pull-left-right-forward",
                                  "--condition", "eyes-open", "--phase", "training", "--trials", "4",
                                  "--device", "sim:novice:average", "--countdown", "0", "--json"};
    if (!extra.empty()) args.push_back(extra);
    return args;
  }

  Scratch scratch_{"disk_full"};
  std::vector<fs::path> mounts_;
};

#define REQUIRE_PRIVATE_MOUNTS()                                                                         \
  if (!PrivateMounts()) GTEST_SKIP() << "no private mount namespace here (unshare: " << std::strerror(errno) \
                                     << "); the file-size-limit tests still run"

// -- a full disk (ENOSPC) ---------------------------------------------------------------------------

TEST_F(DiskFull, ModelSaveOnAFullDiskKeepsTheOldModel) {
  REQUIRE_PRIVATE_MOUNTS();
  const fs::path disk = scratch_.path() / "disk";
  SmallDisk(disk, 1 << 20);
  const std::string model = (disk / "model.json").string();
  ASSERT_EQ(RunCli({"fit", kDemos, "--k", "3", "--out", model}, scratch_.path()).end.exit_code, 0);
  const std::string old = ReadWhole(model);
  Fill(disk, 1024);
  const CliRun run = RunCli({"fit", kDemos, "--k", "5", "--out", model}, scratch_.path());
  EXPECT_EQ(run.end.exit_code, 3) << run.err;
  EXPECT_TRUE(Contains(run.err, "error: " + model + ": cannot write: no space left on the disk (ENOSPC)")) << run.err;
  EXPECT_TRUE(Contains(run.err, "the previous file, if any, is unchanged")) << run.err;
  EXPECT_EQ(ReadWhole(model), old);
  EXPECT_TRUE(LeftoverFiles(disk).empty()) << LeftoverFiles(disk).front();
}

TEST_F(DiskFull, RecordingOnAFullDiskFailsLoudlyAndKeepsWholeRows) {
  REQUIRE_PRIVATE_MOUNTS();
  const fs::path disk = scratch_.path() / "disk";
  SmallDisk(disk, 1 << 20);
  const fs::path demos = disk / "demos";
  fs::create_directories(demos);
  core::WriteFileAtomic((demos / "earlier.csv").string(), "t,x,y,z\n0,0,0,0\n0.001,0,0,0\n");
  Fill(disk, 16 << 10);  // room for a quarter of a second of 1 kHz rows
  const CliRun run =
      RunCli({"record", "--device", "sim:expert:pull-left-right-forward", "--demos", "1", "--out", demos.string()},
             scratch_.path());
  const std::string partial = (demos / "demo_01.csv.partial").string();
  EXPECT_EQ(run.end.exit_code, 1) << run.err;
  EXPECT_TRUE(Contains(run.err, "error: recording demo 1: " + partial + ": cannot write the recording: no space left "
                                "on the disk (ENOSPC)"))
      << run.err;
  EXPECT_FALSE(fs::exists(demos / "demo_01.csv")) << "a failed recording must not look complete";
  // what reached the disk is a readable recording of whole rows
  const dev::testing::RecordingFile file = dev::testing::ReadRecording(partial);
  EXPECT_TRUE(file.ok) << file.error;
  EXPECT_EQ(ReadWhole(partial).back(), '\n');
  EXPECT_EQ(ReadWhole((demos / "earlier.csv").string()), "t,x,y,z\n0,0,0,0\n0.001,0,0,0\n");
}

TEST_F(DiskFull, TrainingOnAFullDiskKeepsTheEarlierTrialsAndResumesWhenThereIsRoom) {
  REQUIRE_PRIVATE_MOUNTS();
  const fs::path disk = scratch_.path() / "disk";
  SmallDisk(disk, 8 << 20);
  const std::string ws = (disk / "ws").string();
  core::TraineeStore store(ws);
  // a first session measures what a session and a trial take on this disk (tmpfs counts pages)
  ASSERT_EQ(RunCli(Train(ws), scratch_.path()).end.exit_code, 0);
  const std::vector<core::SessionSummary> first = store.ListSessions("dee");
  ASSERT_EQ(first.size(), 1u);
  const fs::path dir = store.SessionDir("dee", first[0].id);
  const auto pages = [&](const char* name) { return (fs::file_size(dir / name) + 4095) / 4096 * 4096; };
  const std::size_t trial = pages("trial_001.csv") + pages("trial_001.json");
  // room for the new session's files and two and a half trials
  Fill(disk, pages("model.json") + pages("session.json") + 2 * trial + trial / 2);
  const CliRun full = RunCli(Train(ws), scratch_.path());
  EXPECT_EQ(full.end.exit_code, 3) << full.out;
  EXPECT_TRUE(Contains(full.err, "/trial_003.")) << "the message names the trial file: " << full.err;
  EXPECT_TRUE(Contains(full.err, ": cannot write: no space left on the disk (ENOSPC)")) << full.err;
  // the two trials that fitted are stored and readable; nothing half-written stands in for a file
  std::vector<std::string> problems;
  const std::vector<core::SessionSummary> sessions = store.ListSessions("dee", &problems);
  EXPECT_TRUE(problems.empty()) << problems.front();
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[1].trials_done, 2);
  EXPECT_FALSE(sessions[1].complete);
  const fs::path second = store.SessionDir("dee", sessions[1].id);
  EXPECT_FALSE(fs::exists(second / "trial_003.json"));
  // its trajectory may have fitted before its record did: then it is whole
  if (fs::exists(second / "trial_003.csv")) {
    EXPECT_NO_THROW(core::LoadDemoFile((second / "trial_003.csv").string()));
  }
  EXPECT_TRUE(LeftoverFiles(ws).empty()) << LeftoverFiles(ws).front();
  EXPECT_EQ(core::LoadTraineeHistory(store, "dee").rows.size(), 6u);
  // room again: the session resumes at trial 3 and completes
  fs::remove(disk / "filler");
  const CliRun again = RunCli(Train(ws, "--resume"), scratch_.path());
  ASSERT_EQ(again.end.exit_code, 0) << again.err;
  const nlohmann::json j = nlohmann::json::parse(again.out);
  EXPECT_EQ(j["session"], sessions[1].id);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(core::LoadTraineeHistory(store, "dee").rows.size(), 8u);
}

TEST_F(DiskFull, CsvExportOnAFullDiskKeepsTheOldExport) {
  REQUIRE_PRIVATE_MOUNTS();
  const fs::path disk = scratch_.path() / "disk";
  SmallDisk(disk, 4 << 20);
  const std::string ws = (disk / "ws").string(), csv = (disk / "export.csv").string();
  ASSERT_EQ(RunCli(Train(ws), scratch_.path()).end.exit_code, 0);
  const std::vector<std::string> history{"history", "--workspace", ws, "--trainee", "dee", "--csv", csv};
  ASSERT_EQ(RunCli(history, scratch_.path()).end.exit_code, 0);
  const std::string old = ReadWhole(csv);
  ASSERT_FALSE(old.empty());
  Fill(disk, 0);
  const CliRun run = RunCli(history, scratch_.path());
  EXPECT_EQ(run.end.exit_code, 3) << run.err;
  EXPECT_TRUE(Contains(run.err, csv + ": cannot write: no space left on the disk (ENOSPC)")) << run.err;
  EXPECT_EQ(ReadWhole(csv), old);
  EXPECT_TRUE(LeftoverFiles(disk).empty());
}

// -- a read-only folder (EROFS) ---------------------------------------------------------------------

TEST_F(DiskFull, AReadOnlyWorkspaceRefusesEveryWriteAndStillReads) {
  REQUIRE_PRIVATE_MOUNTS();
  const std::string ws = scratch_ / "ws", model = scratch_ / "ws/skills/mine/model.json";
  ASSERT_EQ(RunCli(Train(ws), scratch_.path()).end.exit_code, 0);
  fs::create_directories(fs::path(model).parent_path() / "demos");
  ASSERT_EQ(RunCli({"fit", kDemos, "--k", "3", "--out", model}, scratch_.path()).end.exit_code, 0);
  const std::string old = ReadWhole(model);
  ReadOnly(ws);

  const CliRun fit = RunCli({"fit", kDemos, "--k", "4", "--out", model}, scratch_.path());
  EXPECT_EQ(fit.end.exit_code, 3);
  EXPECT_TRUE(Contains(fit.err, model + ": cannot write into folder")) << fit.err;
  EXPECT_TRUE(Contains(fit.err, "the file system is read-only (EROFS)")) << fit.err;
  EXPECT_EQ(ReadWhole(model), old);

  const std::string demos = scratch_ / "ws/skills/mine/demos";
  const CliRun record =
      RunCli({"record", "--device", "sim:expert:pull-left-right-forward", "--demos", "1", "--out", demos}, scratch_.path());
  EXPECT_EQ(record.end.exit_code, 3) << record.err;
  EXPECT_TRUE(Contains(record.err, demos)) << record.err;
  EXPECT_TRUE(Contains(record.err, "read-only (EROFS)")) << record.err;

  const CliRun train = RunCli(Train(ws), scratch_.path());
  EXPECT_NE(train.end.exit_code, 0);
  EXPECT_TRUE(Contains(train.err, ws)) << train.err;
  EXPECT_TRUE(Contains(train.err, "read-only")) << train.err;

  const std::string csv = scratch_ / "ws/export.csv";
  const CliRun export_run = RunCli({"history", "--workspace", ws, "--trainee", "dee", "--csv", csv}, scratch_.path());
  EXPECT_EQ(export_run.end.exit_code, 3);
  EXPECT_TRUE(Contains(export_run.err, csv + ": cannot write into folder")) << export_run.err;

  // reading is not writing: the history is still there
  const CliRun history = RunCli({"history", "--workspace", ws, "--trainee", "dee", "--json"}, scratch_.path());
  EXPECT_EQ(history.end.exit_code, 0) << history.err;
  EXPECT_EQ(nlohmann::json::parse(history.out)["trials"].size(), 4u);
  EXPECT_TRUE(LeftoverFiles(ws).empty());
}

// -- the file-size limit (EFBIG): no privileges needed ------------------------------------------------

TEST_F(DiskFull, FileSizeLimitStopsAModelSaveWithoutHarm) {
  const std::string model = scratch_ / "model.json";
  ASSERT_EQ(RunCli({"fit", kDemos, "--k", "3", "--out", model}, scratch_.path()).end.exit_code, 0);
  const std::string old = ReadWhole(model);
  const CliRun run = RunCli({"fit", kDemos, "--k", "5", "--out", model}, scratch_.path(), FileSizeLimit(2000));
  EXPECT_EQ(run.end.exit_code, 3);
  EXPECT_TRUE(Contains(run.err, model + ": cannot write: file too large for this file system or process limit (EFBIG)"))
      << run.err;
  EXPECT_EQ(ReadWhole(model), old);
  EXPECT_TRUE(LeftoverFiles(scratch_.path()).empty());
}

TEST_F(DiskFull, FileSizeLimitCutsARecordingBackToWholeRows) {
  const std::string demos = scratch_ / "demos";
  const CliRun run = RunCli({"record", "--device", "sim:expert:pull-left-right-forward", "--demos", "1", "--out", demos},
                            scratch_.path(), FileSizeLimit(30000));
  const std::string partial = demos + "/demo_01.csv.partial";
  EXPECT_EQ(run.end.exit_code, 1) << run.err;
  EXPECT_TRUE(Contains(run.err, partial + ": cannot write the recording: file too large")) << run.err;
  EXPECT_TRUE(Contains(run.err, "(EFBIG)")) << run.err;
  EXPECT_FALSE(fs::exists(demos + "/demo_01.csv"));
  // the limit cut a row in the middle; the recorder cut the file back to the last whole row
  const std::string bytes = ReadWhole(partial);
  ASSERT_FALSE(bytes.empty());
  EXPECT_LE(bytes.size(), 30000u);
  EXPECT_EQ(bytes.back(), '\n');
  const dev::testing::RecordingFile file = dev::testing::ReadRecording(partial);
  EXPECT_TRUE(file.ok) << file.error;
  EXPECT_GT(file.rows.size(), 100u);
}

// the recorder tells its owner: an error naming the file and the cause, counted as a failed file
// and samples that never reached the disk (the owner decides; nothing is dropped silently)
TEST_F(DiskFull, TheRecorderReportsAWriteFailureToItsOwner) {
  const std::string path = scratch_ / "rec.csv";
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 8000;
  dev::RecorderOptions options;
  options.writer_thread = false;
  options.flush_period_s = 1e-9;  // every Pump writes
  dev::Recorder recorder(options);
  recorder.StartFile(path);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  dev::RecordSample sample;
  for (int i = 0; i < 1000; ++i) {
    sample.t_s = 1e-3 * i;
    sample.p_D_m = {0.01 * std::sin(i * 1e-2), 0.02, -0.01};
    recorder.OnTick(sample);
    if (i % 50 == 49) recorder.Pump();
  }
  recorder.Stop();
  recorder.OnTick(sample);
  recorder.Pump();
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  const dev::RecorderCounters c = recorder.counters();
  EXPECT_EQ(c.files_failed, 1);
  EXPECT_EQ(c.files_completed, 0);
  EXPECT_GT(c.samples_unwritten, 0u);
  EXPECT_EQ(c.samples_written + c.samples_unwritten, 1000u) << "every sample is either written or counted as lost";
  const std::string error = recorder.TakeError();
  EXPECT_TRUE(Contains(error, path + ".partial: cannot write the recording: file too large")) << error;
  const dev::testing::RecordingFile file = dev::testing::ReadRecording(path + ".partial");
  EXPECT_TRUE(file.ok) << file.error;
  EXPECT_EQ(file.rows.size(), c.samples_written);
}

// -- a file where a folder should be (ENOTDIR), and devices --------------------------------------------

TEST_F(DiskFull, AFileWhereAFolderShouldBeIsAClearError) {
  const std::string file = scratch_ / "plain";
  core::WriteFileAtomic(file, "not a folder\n");
  const CliRun fit = RunCli({"fit", kDemos, "--k", "3", "--out", file + "/model.json"}, scratch_.path());
  EXPECT_EQ(fit.end.exit_code, 3);
  EXPECT_TRUE(Contains(fit.err, file + "/model.json: cannot write into folder '" + file +
                                    "': a part of the path is not a folder (ENOTDIR)"))
      << fit.err;
  const CliRun record = RunCli(
      {"record", "--device", "sim:expert:pull-left-right-forward", "--demos", "1", "--out", file + "/demos"}, scratch_.path());
  EXPECT_EQ(record.end.exit_code, 3);
  EXPECT_TRUE(Contains(record.err, file + "/demos")) << record.err;
  const CliRun train = RunCli(Train(file + "/ws"), scratch_.path());
  EXPECT_NE(train.end.exit_code, 0);
  EXPECT_TRUE(Contains(train.err, file + "/ws")) << train.err;
  EXPECT_EQ(ReadWhole(file), "not a folder\n");
}

TEST_F(DiskFull, OutputToAFullDeviceFailsAndDevicesAreNeverReplaced) {
  const std::string ws = scratch_ / "ws";
  ASSERT_EQ(RunCli(Train(ws), scratch_.path()).end.exit_code, 0);
  // stdout on /dev/full: the JSON cannot be written, so the command fails
  const CliRun json = RunCli({"history", "--workspace", ws, "--trainee", "dee", "--json"}, scratch_.path(), [] {
    if (!std::freopen("/dev/full", "w", stdout)) std::_Exit(125);
  });
  EXPECT_EQ(json.end.exit_code, 1);
  EXPECT_TRUE(Contains(json.err, "cannot write the output (stdout): no space left on the disk (ENOSPC)")) << json.err;
  // an atomic write would rename a file over the device: refused
  const CliRun csv = RunCli({"history", "--workspace", ws, "--trainee", "dee", "--csv", "/dev/full"}, scratch_.path());
  EXPECT_EQ(csv.end.exit_code, 3);
  EXPECT_TRUE(Contains(csv.err, "/dev/full: cannot write: it is a device, pipe or socket")) << csv.err;
  struct stat info {};
  ASSERT_EQ(::stat("/dev/full", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
}

}  // namespace
}  // namespace hst::crash_test
