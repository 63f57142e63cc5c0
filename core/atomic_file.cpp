#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace hst::core {

namespace {

constexpr std::size_t kWriteBufferBytes = 1 << 16;

// what a failed system call means for the user, in words
std::string Cause(int error_number) {
  switch (error_number) {
    case ENOSPC: return "no space left on the disk";
    case EDQUOT: return "disk quota exceeded";
    case EFBIG: return "file too large for this file system or process limit";
    case EROFS: return "the file system is read-only";
    case EACCES:
    case EPERM: return "permission denied (is the folder read-only?)";
    case ENOENT: return "the folder does not exist";
    case ENOTDIR: return "a part of the path is not a folder";
    case EISDIR: return "it is a folder";
    case ENAMETOOLONG: return "the name is too long";
    default: return std::strerror(error_number);
  }
}

std::string ParentFolder(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// fsync a folder so a rename inside it is durable; some file systems refuse, which is harmless
void SyncFolder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw InputError("cannot write a file with an empty name");
  struct stat target {};
  const bool exists = ::stat(path_.c_str(), &target) == 0;
  if (exists && S_ISDIR(target.st_mode)) throw InputError(path_, 0, 0, "cannot write: it is a folder");

  // a unique temporary name next to the target, so the final rename never crosses file systems
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path p(path_);
  const std::string folder = ParentFolder(path_);
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    temp_path_ = (std::filesystem::path(folder) / ("." + p.filename().string() + "." + std::to_string(::getpid()) +
                                                   "." + std::to_string(counter++) + ".tmp"))
                     .string();
    fd_ = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && errno != EEXIST) {
      const int e = errno;
      temp_path_.clear();
      throw InputError(path_, 0, 0, "cannot write into folder '" + folder + "': " + Cause(e));
    }
  }
  if (fd_ < 0) throw InputError(path_, 0, 0, "cannot create a temporary file in '" + folder + "'");
  // a replaced file keeps its permissions
  if (exists) ::fchmod(fd_, target.st_mode & 07777);
  buffer_.reserve(kWriteBufferBytes);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temp_path_.empty()) ::unlink(temp_path_.c_str());
}

void AtomicFileWriter::Write(std::string_view bytes) {
  HST_ASSERT(fd_ >= 0 && !committed_ && "Write after Commit or after a failure");
  if (buffer_.size() + bytes.size() > kWriteBufferBytes) FlushBuffer();
  // large pieces go straight to the file instead of through the buffer
  if (bytes.size() >= kWriteBufferBytes)
    WriteAll(bytes);
  else
    buffer_.append(bytes);
}

void AtomicFileWriter::FlushBuffer() {
  WriteAll(buffer_);
  buffer_.clear();
}

void AtomicFileWriter::WriteAll(std::string_view bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) Fail("cannot write", errno);
    done += static_cast<std::size_t>(n);
  }
}

void AtomicFileWriter::Commit() {
  HST_ASSERT(fd_ >= 0 && !committed_ && "Commit called twice or after a failure");
  FlushBuffer();
  // data on disk before the name points at it, or a crash could publish an empty file
  if (::fsync(fd_) != 0) Fail("cannot write", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) Fail("cannot write", errno);
  if (::rename(temp_path_.c_str(), path_.c_str()) != 0) Fail("cannot replace", errno);
  committed_ = true;
  SyncFolder(ParentFolder(path_));
}

void AtomicFileWriter::Fail(const std::string& action, int error_number) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(temp_path_.c_str());
  temp_path_.clear();
  throw InputError(path_, 0, 0, action + ": " + Cause(error_number) + "; the previous file, if any, is unchanged");
}

void WriteFileAtomic(const std::string& path, std::string_view contents) {
  AtomicFileWriter writer(path);
  writer.Write(contents);
  writer.Commit();
}

std::string ReadFileLimited(const std::string& path, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    throw InputError(path, 0, 0, std::string("cannot open: ") + (e == ENOENT ? "no such file" : Cause(e)));
  }
  struct stat info {};
  if (::fstat(fd, &info) == 0 && S_ISDIR(info.st_mode)) {
    ::close(fd);
    throw InputError(path, 0, 0, "cannot read: it is a folder, not a file");
  }
  const auto too_large = [&] {
    ::close(fd);
    return InputError(path, 0, 0, "file is larger than the limit of " + std::to_string(max_bytes) + " bytes");
  };
  if (S_ISREG(info.st_mode) && static_cast<std::size_t>(info.st_size) > max_bytes) throw too_large();

  // read until end of file; pipes and devices report no size, so count while reading
  std::string contents;
  if (S_ISREG(info.st_mode)) contents.reserve(static_cast<std::size_t>(info.st_size));
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw InputError(path, 0, 0, std::string("cannot read: ") + Cause(e));
    }
    if (n == 0) break;
    if (contents.size() + static_cast<std::size_t>(n) > max_bytes) throw too_large();
    contents.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return contents;
}

}  // namespace hst::core
