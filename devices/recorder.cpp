#include "devices/recorder.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"

namespace hst::dev {

namespace {

constexpr const char* kHeader = "t,x,y,z,vx,vy,vz,fx,fy,fz,buttons\n";

std::int64_t MonotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// write every byte, retrying short writes and interruptions; false on error (errno set), with
// *written the bytes that did reach the file
bool WriteAll(int fd, const char* data, std::size_t size, std::size_t* written) {
  *written = 0;
  while (*written < size) {
    const ssize_t n = ::write(fd, data + *written, size - *written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    *written += static_cast<std::size_t>(n);
  }
  return true;
}

// the folder a file goes into must exist and be writable
void CheckWritableFolder(const std::string& path, const std::string& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw core::InputError(path, 0, 0, "cannot record here: the folder '" + folder + "' does not exist");
  }
  if (::access(folder.c_str(), W_OK) != 0) {
    throw core::InputError(path, 0, 0, "cannot record here: the folder '" + folder +
                                           "' is not writable: " + core::DescribeFileError(errno));
  }
}

std::string FolderOf(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

}  // namespace

Recorder::Recorder(const RecorderOptions& options) : options_(options), ring_(options.ring_capacity) {
  HST_ASSERT(options.flush_period_s > 0 && options.writer_wake_s > 0 && "recorder periods must be positive");
  HST_ASSERT(options.ring_capacity >= 16 && "the recorder ring needs some room");
  if (options_.writer_thread) writer_ = std::thread(&Recorder::WriterMain, this);
}

Recorder::~Recorder() {
  StopWriterThread();
  Pump();
  if (fd_ >= 0) CloseFile(true);
}

// ---------------------------------------------------------------------------------------------
// application thread

void Recorder::StartFile(const std::string& path) {
  CheckWritableFolder(path, FolderOf(path));
  std::uint64_t generation = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation = ++next_generation_;
    paths_[generation] = path;
  }
  request_.store((generation << 1) | 1u, std::memory_order_release);
}

void Recorder::Stop() {
  std::uint64_t generation = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation = ++next_generation_;
  }
  request_.store(generation << 1, std::memory_order_release);
}

void Recorder::ArmButton(const std::string& folder, int first_index) {
  CheckWritableFolder(folder, folder);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    button_folder_ = folder;
    button_index_ = first_index;
  }
  button_armed_.store(true, std::memory_order_release);
}

void Recorder::DisarmButton() { button_armed_.store(false, std::memory_order_release); }

RecorderCounters Recorder::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  RecorderCounters c = counters_;
  c.samples_dropped = dropped_.load(std::memory_order_relaxed);
  return c;
}

std::string Recorder::TakeError() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string e;
  e.swap(error_);
  return e;
}

std::string Recorder::last_file() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_file_;
}

// ---------------------------------------------------------------------------------------------
// servo thread: copy into the ring, nothing else

void Recorder::OnTick(const RecordSample& sample) {
  bool want_start = false, want_stop = false;
  std::uint64_t generation = 0;
  const std::uint64_t request = request_.load(std::memory_order_acquire);
  if (request != loop_seen_request_) {
    loop_seen_request_ = request;
    want_start = (request & 1u) != 0;
    want_stop = !want_start;
    generation = request >> 1;
  }
  const bool down = (sample.buttons & options_.record_button_mask) != 0;
  if (button_armed_.load(std::memory_order_acquire)) {
    if (down && !loop_button_was_down_) {
      want_start = true;
      generation = 0;
    } else if (!down && loop_button_was_down_ && loop_recording_ && loop_generation_ == 0) {
      want_stop = true;
    }
  }
  loop_button_was_down_ = down;

  // markers always fit: samples leave two slots free
  Item item;
  if ((want_stop || want_start) && loop_recording_) {
    item.kind = ItemKind::kEnd;
    ring_.Push(item);
    loop_recording_ = false;
  }
  if (want_start) {
    item.kind = ItemKind::kBegin;
    item.generation = generation;
    ring_.Push(item);
    loop_recording_ = true;
    loop_generation_ = generation;
    loop_t0_s_ = sample.t_s;
  }
  if (!loop_recording_) return;
  item.kind = ItemKind::kSample;
  item.sample = sample;
  item.sample.t_s = sample.t_s - loop_t0_s_;
  if (ring_.SizeApprox() + 2 >= ring_.capacity() || !ring_.Push(item)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
  }
}

// ---------------------------------------------------------------------------------------------
// writer

void Recorder::StopWriterThread() {
  if (!writer_.joinable()) return;
  writer_stop_.store(true, std::memory_order_release);
  writer_.join();
}

void Recorder::WriterMain() {
  const auto wake = std::chrono::nanoseconds(static_cast<std::int64_t>(options_.writer_wake_s * 1e9));
  while (!writer_stop_.load(std::memory_order_acquire)) {
    Pump();
    std::this_thread::sleep_for(wake);
  }
  Pump();
}

std::size_t Recorder::Pump() {
  std::lock_guard<std::mutex> pump_lock(pump_mutex_);
  std::size_t n = 0;
  Item item;
  while (ring_.Pop(&item)) {
    Handle(item);
    if (++n % 4096 == 0) FlushRows(false);
  }
  FlushRows(false);
  return n;
}

void Recorder::Handle(const Item& item) {
  switch (item.kind) {
    case ItemKind::kBegin: {
      if (fd_ >= 0) CloseFile(true);
      failed_ = false;
      std::string path;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (item.generation != 0) {
          const auto it = paths_.find(item.generation);
          if (it != paths_.end()) {
            path = it->second;
            paths_.erase(it);
          }
        } else {
          char name[32];
          std::snprintf(name, sizeof(name), "demo_%02d.csv", button_index_++);
          path = (std::filesystem::path(button_folder_) / name).string();
        }
      }
      if (!path.empty()) OpenFile(path);
      break;
    }
    case ItemKind::kSample: {
      if (fd_ < 0) {
        if (failed_) {
          std::lock_guard<std::mutex> lock(mutex_);
          ++counters_.samples_unwritten;
        }
        break;
      }
      const RecordSample& s = item.sample;
      char row[256];
      const int len = std::snprintf(row, sizeof(row), "%.6f,%.7f,%.7f,%.7f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%u\n", s.t_s,
                                    s.p_D_m.x(), s.p_D_m.y(), s.p_D_m.z(), s.v_D_m_per_s.x(), s.v_D_m_per_s.y(),
                                    s.v_D_m_per_s.z(), s.f_cmd_D_N.x(), s.f_cmd_D_N.y(), s.f_cmd_D_N.z(),
                                    static_cast<unsigned>(s.buttons));
      if (len > 0) rows_.append(row, static_cast<std::size_t>(std::min<int>(len, sizeof(row) - 1)));
      ++pending_rows_;
      break;
    }
    case ItemKind::kEnd:
      if (fd_ >= 0) CloseFile(true);
      failed_ = false;
      break;
  }
}

void Recorder::OpenFile(const std::string& path) {
  path_ = path;
  partial_path_ = path + ".partial";
  fd_ = ::open(partial_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    Fail(partial_path_ + ": cannot create the recording: " + core::DescribeFileError(errno));
    return;
  }
  rows_.clear();
  pending_rows_ = 0;
  file_bytes_ = 0;
  std::size_t written = 0;
  if (!WriteAll(fd_, kHeader, std::strlen(kHeader), &written)) {
    const int error_number = errno;
    rows_.clear();
    FailWrite(error_number, 0);
    return;
  }
  file_bytes_ = static_cast<off_t>(std::strlen(kHeader));
  last_flush_ns_ = MonotonicNs();
}

void Recorder::FlushRows(bool force) {
  if (fd_ < 0 || rows_.empty()) return;
  const std::int64_t now = MonotonicNs();
  if (!force && static_cast<double>(now - last_flush_ns_) * 1e-9 < options_.flush_period_s) return;
  // whole rows only, so a reader after a crash never sees a torn line
  std::size_t written = 0;
  if (!WriteAll(fd_, rows_.data(), rows_.size(), &written)) {
    FailWrite(errno, written);
    return;
  }
  file_bytes_ += static_cast<off_t>(rows_.size());
  rows_.clear();
  last_flush_ns_ = now;
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.samples_written += pending_rows_;
  pending_rows_ = 0;
}

void Recorder::CloseFile(bool publish) {
  FlushRows(true);
  if (fd_ < 0) return;  // failed while flushing
  // a full disk may only show at fsync or close (delayed allocation): both count as write errors
  int error_number = ::fsync(fd_) == 0 ? 0 : errno;
  if (::close(fd_) != 0 && error_number == 0) error_number = errno;
  fd_ = -1;
  if (!publish) return;
  if (error_number != 0) {
    Fail(partial_path_ + ": cannot finish the recording: " + core::DescribeFileError(error_number) +
         "; what reached the disk stays in this file");
    return;
  }
  if (std::rename(partial_path_.c_str(), path_.c_str()) != 0) {
    Fail(path_ + ": cannot publish the recording (rename from .partial): " + core::DescribeFileError(errno) +
         "; the recording stays in " + partial_path_);
    return;
  }
  core::SyncFolder(FolderOf(path_));  // the published name survives a power cut
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.files_completed;
  last_file_ = path_;
}

void Recorder::FailWrite(int error_number, std::size_t written) {
  // keep the whole rows that reached the file before the error and cut off a torn one
  const std::size_t last_newline = written == 0 ? std::string::npos : rows_.rfind('\n', written - 1);
  const std::size_t kept = last_newline == std::string::npos ? 0 : last_newline + 1;
  const std::uint64_t kept_rows = static_cast<std::uint64_t>(std::count(rows_.begin(), rows_.begin() + kept, '\n'));
  const int truncate_error = ::ftruncate(fd_, file_bytes_ + static_cast<off_t>(kept)) == 0 ? 0 : errno;
  std::string message = partial_path_ + ": cannot write the recording: " + core::DescribeFileError(error_number);
  message += truncate_error == 0 ? "; the rows written before the error are kept in this file (whole rows)"
                                 : "; the file may end in a torn row (" + core::DescribeFileError(truncate_error) + ")";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.samples_written += kept_rows;
    counters_.samples_unwritten += pending_rows_ - kept_rows;
  }
  Fail(message);
}

void Recorder::Fail(const std::string& message) {
  // keep the partial file: whatever reached it is still a readable recording
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  failed_ = true;
  rows_.clear();
  pending_rows_ = 0;
  std::lock_guard<std::mutex> lock(mutex_);
  error_ = message;
  ++counters_.files_failed;
}

}  // namespace hst::dev
