#include "core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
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
std::string Words(int error_number) {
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

// the pid in ".<name>.<pid>.<n>.tmp" when `entry` is a temporary file of `name`, else 0
pid_t TempFileOwner(const std::string& entry, const std::string& name) {
  const std::string prefix = "." + name + ".";
  constexpr std::string_view kSuffix = ".tmp";
  if (entry.size() <= prefix.size() + kSuffix.size() || entry.compare(0, prefix.size(), prefix) != 0 ||
      entry.compare(entry.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0)
    return 0;
  const std::string middle = entry.substr(prefix.size(), entry.size() - prefix.size() - kSuffix.size());
  const std::size_t dot = middle.find('.');
  if (dot == std::string::npos || dot == 0 || dot > 9) return 0;
  long pid = 0;
  for (std::size_t i = 0; i < middle.size(); ++i) {
    if (i == dot) continue;
    if (middle[i] < '0' || middle[i] > '9') return 0;
    if (i < dot) pid = pid * 10 + (middle[i] - '0');
  }
  return static_cast<pid_t>(pid);
}

std::string ParentFolder(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

}  // namespace

std::string DescribeFileError(int error_number) {
  const char* name = nullptr;
  switch (error_number) {
    case ENOSPC: name = "ENOSPC"; break;
    case EDQUOT: name = "EDQUOT"; break;
    case EFBIG: name = "EFBIG"; break;
    case EROFS: name = "EROFS"; break;
    case EACCES: name = "EACCES"; break;
    case EPERM: name = "EPERM"; break;
    case ENOENT: name = "ENOENT"; break;
    case ENOTDIR: name = "ENOTDIR"; break;
    case EISDIR: name = "EISDIR"; break;
    case ENAMETOOLONG: name = "ENAMETOOLONG"; break;
    case EIO: name = "EIO"; break;
    default: break;
  }
  return name ? Words(error_number) + " (" + name + ")" : Words(error_number);
}

void SyncFolder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

int RemoveStaleTempFiles(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  if (name.empty()) return 0;
  int removed = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(ParentFolder(path), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    const pid_t owner = TempFileOwner(entry, name);
    // a live owner (or our own pid) may still be writing it; only a gone process's file is stale
    // (pids are those of this machine: a workspace shared with another machine keeps its temps)
    if (owner <= 0 || owner == ::getpid() || ::kill(owner, 0) == 0 || errno != ESRCH) continue;
    if (::unlink(it->path().c_str()) == 0) ++removed;
  }
  return removed;
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw InputError("cannot write a file with an empty name");
  struct stat target {};
  const bool exists = ::stat(path_.c_str(), &target) == 0;
  if (exists && S_ISDIR(target.st_mode)) throw InputError(path_, 0, 0, "cannot write: it is a folder");
  if (exists && !S_ISREG(target.st_mode))
    throw InputError(path_, 0, 0, "cannot write: it is a device, pipe or socket, not a regular file");
  RemoveStaleTempFiles(path_);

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
      throw InputError(path_, 0, 0, "cannot write into folder '" + folder + "': " + DescribeFileError(e));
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
  throw InputError(path_, 0, 0, action + ": " + DescribeFileError(error_number) + "; the previous file, if any, is unchanged");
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
    throw InputError(path, 0, 0, std::string("cannot open: ") + (e == ENOENT ? "no such file" : DescribeFileError(e)));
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
      throw InputError(path, 0, 0, std::string("cannot read: ") + DescribeFileError(e));
    }
    if (n == 0) break;
    if (contents.size() + static_cast<std::size_t>(n) > max_bytes) throw too_large();
    contents.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return contents;
}

}  // namespace hst::core
