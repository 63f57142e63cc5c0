#include "core/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace hst::core {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hst_atomic_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }
  std::string File(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // files other than `keep` in the folder: leftovers of a failed write
  int CountFiles() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesAndReplacesLeavingNoTemporaryFile) {
  WriteFileAtomic(File("a.json"), "first");
  EXPECT_EQ(Read(File("a.json")), "first");
  fs::permissions(File("a.json"), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  WriteFileAtomic(File("a.json"), "second, longer");
  EXPECT_EQ(Read(File("a.json")), "second, longer");
  EXPECT_EQ(CountFiles(), 1);
  // a replaced file keeps its permissions
  EXPECT_EQ(fs::status(File("a.json")).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}

TEST_F(AtomicFile, StreamsLargeContentsInPieces) {
  std::string expected;
  {
    AtomicFileWriter w(File("big.csv"));
    for (int i = 0; i < 20000; ++i) {
      const std::string line = std::to_string(i) + ",0.5\n";
      expected += line;
      w.Write(line);
    }
    const std::string block(200000, 'x');
    w.Write(block);
    expected += block;
    // nothing is visible before the commit
    EXPECT_FALSE(fs::exists(File("big.csv")));
    w.Commit();
  }
  EXPECT_EQ(Read(File("big.csv")), expected);
}

TEST_F(AtomicFile, AnAbandonedWriterLeavesTheOldFileAndNoTrace) {
  WriteFileAtomic(File("m.json"), "old");
  {
    AtomicFileWriter w(File("m.json"));
    w.Write("half of the new");
  }
  EXPECT_EQ(Read(File("m.json")), "old");
  EXPECT_EQ(CountFiles(), 1);
}

TEST_F(AtomicFile, NamesThePathWhenTheFolderIsMissingOrTheTargetIsAFolder) {
  try {
    WriteFileAtomic(File("no/such/folder/m.json"), "x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.json: cannot write into folder"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  fs::create_directories(File("sub"));
  try {
    WriteFileAtomic(File("sub"), "x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("it is a folder"), std::string::npos) << e.what();
  }
}

// the check itself, run as an unprivileged user when the tests run as root (root may write into
// read-only folders, so a plain chmod would test nothing)
void WriteIntoReadOnlyFolderOrExit(const std::string& folder, const std::string& file) {
  if (::geteuid() == 0) {
    if (::chown(folder.c_str(), 0, 0) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0) std::_Exit(10);
  }
  try {
    WriteFileAtomic(file, "new");
  } catch (const InputError& e) {
    const std::string m = e.what();
    const bool names_path = m.find(file) == 0;
    const bool says_why = m.find("permission denied (is the folder read-only?)") != std::string::npos;
    std::_Exit(names_path && says_why ? 0 : 11);
  }
  std::_Exit(12);
}

TEST_F(AtomicFile, ReadOnlyFolderIsAClearErrorAndKeepsTheFile) {
  WriteFileAtomic(File("m.json"), "old");
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                            fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(WriteIntoReadOnlyFolderOrExit(dir_.string(), File("m.json")), ::testing::ExitedWithCode(0), "");
  EXPECT_EQ(Read(File("m.json")), "old");
  EXPECT_EQ(CountFiles(), 1);
}

// a full disk, stood in for by the file-size limit: the write fails part-way, the message says so,
// and the old file survives
TEST_F(AtomicFile, WriteFailurePartWayKeepsTheOldFile) {
  WriteFileAtomic(File("m.json"), "old");
  struct rlimit saved {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    WriteFileAtomic(File("m.json"), std::string(100000, 'n'));
  } catch (const InputError& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(message.find("m.json: cannot write: file too large"), std::string::npos) << message;
  EXPECT_NE(message.find("the previous file, if any, is unchanged"), std::string::npos) << message;
  EXPECT_EQ(Read(File("m.json")), "old");
  EXPECT_EQ(CountFiles(), 1);
}

TEST_F(AtomicFile, BoundedReadRefusesLargeFilesFoldersAndMissingFiles) {
  WriteFileAtomic(File("a.txt"), "0123456789");
  EXPECT_EQ(ReadFileLimited(File("a.txt"), 10), "0123456789");
  EXPECT_THROW(ReadFileLimited(File("a.txt"), 9), InputError);
  EXPECT_THROW(ReadFileLimited(dir_.string(), 100), InputError);
  EXPECT_THROW(ReadFileLimited(File("none"), 100), InputError);
  // a device without a size is cut off by counting
  EXPECT_THROW(ReadFileLimited("/dev/zero", 1 << 20), InputError);
}

}  // namespace
}  // namespace hst::core
