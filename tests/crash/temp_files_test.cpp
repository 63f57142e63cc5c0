// Temporary files of atomic writes: a killed writer's are recognised by name and pid and removed
// by the next write of the same target; a live process's, other targets' and look-alikes stay.
#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "tests/crash/crash_test_support.h"

namespace hst::crash_test {
namespace {

namespace fs = std::filesystem;

// the pid of a process that has ended (and been reaped)
pid_t DeadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) std::_Exit(0);
  Wait(pid);
  return pid;
}

TEST(TempFiles, TheNextWriteRemovesOnlyTheTempFilesOfGoneProcesses) {
  Scratch dir("temp_files");
  const std::string dead = std::to_string(DeadPid()), alive = std::to_string(::getppid()),
                    mine = std::to_string(::getpid());
  const std::vector<std::string> stale{".m.json." + dead + ".0.tmp", ".m.json." + dead + ".17.tmp"};
  const std::vector<std::string> kept{".m.json." + alive + ".0.tmp",  // its owner may still write it
                                      ".m.json." + mine + ".99.tmp",  // ours
                                      ".n.json." + dead + ".0.tmp",   // another target's
                                      ".m.json.tmp", ".m.json.x.0.tmp", "m.json." + dead + ".0.tmp", ".m.json." + dead + ".tmp"};
  for (const std::string& name : stale) core::WriteFileAtomic(dir / name, "half");
  for (const std::string& name : kept) core::WriteFileAtomic(dir / name, "other");
  core::WriteFileAtomic(dir / "m.json", "{}");
  for (const std::string& name : stale) EXPECT_FALSE(fs::exists(dir / name)) << name;
  for (const std::string& name : kept) EXPECT_TRUE(fs::exists(dir / name)) << name;
  EXPECT_EQ(ReadWhole(dir / "m.json"), "{}");
  EXPECT_EQ(core::RemoveStaleTempFiles(dir / "m.json"), 0);
}

TEST(TempFiles, ADeviceOrPipeIsNeverReplacedByAFile) {
  Scratch dir("temp_files_fifo");
  const std::string fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    core::WriteFileAtomic(fifo, "x");
    FAIL() << "wrote over a pipe";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fifo + ": cannot write: it is a device, pipe or socket"), std::string::npos)
        << e.what();
  }
  struct stat info {};
  ASSERT_EQ(::stat(fifo.c_str(), &info), 0);
  EXPECT_TRUE(S_ISFIFO(info.st_mode));
  EXPECT_EQ(FilesWhere(dir.path(), [](const std::string&) { return true; }).size(), 1u);
}

}  // namespace
}  // namespace hst::crash_test
