// Atomic file writes and bounded file reads.
//
// Every file the program writes (models, demonstration sets, reproductions) goes through
// AtomicFileWriter: the bytes go to a temporary file in the target's folder, which is flushed to
// disk (fsync) and then renamed over the target, and the folder itself is fsynced so the rename
// survives a power cut. A reader therefore sees either the old file or the complete new one, and
// when anything fails (read-only folder, disk full) the old file is left untouched, the temporary
// file is removed and an InputError names the path and the cause. A temporary file left by a
// process that was killed (".<name>.<pid>.<n>.tmp", never read as data: loaders skip dot-files)
// is removed by the next write of the same target once that process is gone.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace hst::core {

// what a failed file operation's errno means, in words ("no space left on the disk (ENOSPC)")
std::string DescribeFileError(int error_number);

// the temporary files of dead processes next to `path` (".<name>.<pid>.<n>.tmp"), removed; returns
// how many. AtomicFileWriter calls it for its target; exposed for tests and for clean-up on start
int RemoveStaleTempFiles(const std::string& path);

// fsync a folder so renames inside it survive a power cut (best effort: some file systems refuse)
void SyncFolder(const std::string& folder);

// write a whole file atomically; throws InputError naming `path` on failure
void WriteFileAtomic(const std::string& path, std::string_view contents);

// read a whole file; throws InputError naming `path` when it cannot be opened, is a folder, or is
// larger than max_bytes (so a hostile or mistaken path cannot exhaust memory)
std::string ReadFileLimited(const std::string& path, std::size_t max_bytes);

// a file written in pieces and published atomically by Commit(); destroying an uncommitted writer
// removes the temporary file and leaves the target as it was
class AtomicFileWriter {
 public:
  // creates the temporary file; throws InputError (also when the target exists and is not a
  // regular file: a rename would replace a device, pipe or socket with a file)
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  // append bytes (buffered); throws InputError on a write error
  void Write(std::string_view bytes);
  // flush, fsync, rename over the target, fsync the folder; throws InputError on failure
  void Commit();

  const std::string& path() const { return path_; }

 private:
  void FlushBuffer();
  void WriteAll(std::string_view bytes);
  [[noreturn]] void Fail(const std::string& action, int error_number);

  std::string path_;       // the target file
  std::string temp_path_;  // the temporary file next to it
  std::string buffer_;     // bytes not yet written to the temporary file
  int fd_ = -1;            // the temporary file, -1 once closed
  bool committed_ = false;
};

}  // namespace hst::core
