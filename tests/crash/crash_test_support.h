// Helpers of the crash-consistency and disk-full tests: scratch folders, child processes (the CLI
// at HST_CLI_PATH or a forked helper) in their own process group, the helper's progress reports
// through a pipe, and the models a helper saves (version k, byte-exact).
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/skill_model.h"

namespace hst::crash_test {

inline std::int64_t MonotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

inline std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// a fresh folder under the system's temporary folder, removed by the destructor
class Scratch {
 public:
  explicit Scratch(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("hst_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// one progress report of a helper: written whole (smaller than PIPE_BUF, so never interleaved)
// clang-format off
struct Report {
  std::int32_t kind = 0;                 // what happened (the test's enum)
  std::int32_t index = 0;                // which file or version
  std::int64_t value = 0;                // e.g. a CLOCK_MONOTONIC time, ns
};
// clang-format on

inline void SendReport(int fd, std::int32_t kind, std::int32_t index, std::int64_t value = 0) {
  const Report r{kind, index, value};
  if (::write(fd, &r, sizeof r) != static_cast<ssize_t>(sizeof r)) std::_Exit(90);
}

// the reports waiting in the pipe; blocks until `until_kind` arrives (or timeout_ms passes) when
// until_kind is not 0, else reads to end of file
inline std::vector<Report> ReadReports(int fd, std::int32_t until_kind = 0, int timeout_ms = 10000) {
  std::vector<Report> reports;
  std::string bytes;
  const std::int64_t deadline = MonotonicNs() + static_cast<std::int64_t>(timeout_ms) * 1000000;
  for (;;) {
    if (until_kind != 0) {
      pollfd p{fd, POLLIN, 0};
      const int left_ms = static_cast<int>((deadline - MonotonicNs()) / 1000000);
      if (left_ms <= 0 || ::poll(&p, 1, left_ms) <= 0) break;
    }
    char chunk[4096];
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(chunk, static_cast<std::size_t>(n));
    bool found = false;
    while (bytes.size() >= sizeof(Report)) {
      Report r;
      std::memcpy(&r, bytes.data(), sizeof r);
      bytes.erase(0, sizeof r);
      reports.push_back(r);
      found = found || r.kind == until_kind;
    }
    if (until_kind != 0 && found) break;
  }
  return reports;
}

// how a child process ended
// clang-format off
struct ChildEnd {
  int exit_code = -1;                    // -1 when killed by a signal
  int signal = 0;                        // the signal that ended it, 0 when it exited
};
// clang-format on

inline ChildEnd Wait(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ChildEnd end;
  if (WIFEXITED(status)) end.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) end.signal = WTERMSIG(status);
  return end;
}

// what to do in a child between fork and exec
using ChildSetup = std::function<void()>;

// start the CLI with `args` (no shell), stdout and stderr to files; process group `group` (0: its
// own); `setup` runs in the child before exec (rlimits, signal dispositions, mounts)
inline pid_t SpawnCli(const std::vector<std::string>& args, const std::string& out_path, const std::string& err_path,
                      pid_t group = 0, const ChildSetup& setup = {}) {
  std::fflush(nullptr);  // or the child's freopen writes our buffered output a second time
  const pid_t pid = ::fork();
  if (pid != 0) {
    if (pid > 0) ::setpgid(pid, group == 0 ? pid : group);
    return pid;
  }
  ::setpgid(0, group);
  if (!std::freopen(out_path.c_str(), "w", stdout) || !std::freopen(err_path.c_str(), "w", stderr)) std::_Exit(127);
  if (setup) setup();
  std::vector<std::string> copy = args;
  std::string program = HST_CLI_PATH;
  std::vector<char*> argv{program.data()};
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(program.c_str(), argv.data());
  std::_Exit(127);
}

// a finished CLI run
// clang-format off
struct CliRun {
  ChildEnd end;
  std::string out;                       // stdout
  std::string err;                       // stderr
};
// clang-format on

inline CliRun RunCli(const std::vector<std::string>& args, const std::string& scratch_folder,
                     const ChildSetup& setup = {}) {
  const std::string out = scratch_folder + "/.cli_stdout", err = scratch_folder + "/.cli_stderr";
  CliRun run;
  run.end = Wait(SpawnCli(args, out, err, 0, setup));
  run.out = ReadWhole(out);
  run.err = ReadWhole(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return run;
}

// version k of a model: the base model with k in its training record and a shift of k * 1e-9 in
// one mean, so every version has its own bytes and all are valid models
inline core::SkillModel ModelVersion(const core::SkillModel& base, int k) {
  core::SkillModel m = base;
  if (!m.training) m.training = core::TrainingRecord{};
  m.training->seed = static_cast<unsigned long long>(k);
  m.gmm.means(0, m.gmm.means.cols() - 1) += 1e-9 * k;
  return m;
}

// files in `folder` (not recursive) whose names satisfy `pred`
inline std::vector<std::string> FilesWhere(const std::filesystem::path& folder,
                                           const std::function<bool(const std::string&)>& pred) {
  std::vector<std::string> names;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (pred(name)) names.push_back(name);
  }
  return names;
}

inline bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace hst::crash_test
