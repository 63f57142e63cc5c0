// Records what the servo loop sees and commands, every tick, to CSV files that survive a crash.
//
// The servo thread hands each tick's sample to OnTick, which only copies it into a lock-free
// ring (no allocation, no I/O). A writer thread (or, in virtual time, whoever calls Pump) drains
// the ring and streams rows to `<path>.partial`, writing them to the kernel at least every
// flush_period_s (default 50 ms) so that a killed process loses at most ~100 ms; Stop publishes
// the file under its final name (fsync + rename), so a complete recording never looks partial.
//
// CSV columns:  t,x,y,z,vx,vy,vz,fx,fy,fz,buttons
//   t        s since the recording began;   x,y,z   grip position, device frame, m
//   vx..vz   grip velocity, m/s;            fx..fz  force commanded after the safety filter, N
//   buttons  grip button bits
//
// Start and stop by API (StartFile/Stop) or by a grip button (ArmButton: every press-and-release
// of the record button becomes folder/demo_NN.csv). Requests take effect at the next tick, in
// order, because the servo thread turns them into begin/end markers in the same ring as the data.
#pragma once

#include <sys/types.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>

#include "devices/spsc_ring.h"

namespace hst::dev {

// clang-format off
struct RecordSample {
  double t_s = 0.0;                                   // loop time of the tick, s
  Eigen::Vector3d p_D_m = Eigen::Vector3d::Zero();    // grip position, m
  Eigen::Vector3d v_D_m_per_s = Eigen::Vector3d::Zero();  // grip velocity, m/s
  Eigen::Vector3d f_cmd_D_N = Eigen::Vector3d::Zero();    // force after the safety filter, N
  std::uint32_t buttons = 0;
};

struct RecorderOptions {
  std::size_t ring_capacity = 1u << 16;  // samples buffered between servo and writer (65 s at 1 kHz)
  double flush_period_s = 0.05;          // rows reach the kernel at least this often
  double writer_wake_s = 0.01;           // the writer thread polls the ring this often
  std::uint32_t record_button_mask = 0x4;  // ArmButton: the Falcon's centre button
  bool writer_thread = true;             // run a writer thread; false: the caller Pumps (virtual time)
};

struct RecorderCounters {
  std::uint64_t samples_written = 0;     // rows written to files
  std::uint64_t samples_dropped = 0;     // samples lost because the ring was full
  int files_completed = 0;               // recordings published under their final name
  int files_failed = 0;                  // recordings abandoned after an I/O error
  std::uint64_t samples_unwritten = 0;   // samples of a failed recording that never reached its file
};
// clang-format on

class Recorder {
 public:
  explicit Recorder(const RecorderOptions& options = {});
  ~Recorder();  // finishes any open file (published as complete)
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // -- application thread -------------------------------------------------------------------------
  // record to `path` from the next tick (an open recording ends first); throws InputError when
  // the folder does not exist or is not writable
  void StartFile(const std::string& path);
  // end the current recording at the next tick
  void Stop();
  // record each press-and-release of the record button to folder/demo_NN.csv, NN from first_index
  void ArmButton(const std::string& folder, int first_index = 1);
  void DisarmButton();

  // stop the writer thread (options.writer_thread), draining the ring first; safe to call twice
  void StopWriterThread();
  // drain the ring and write (what the writer thread does every writer_wake_s); returns the
  // number of samples handled. Call it from one thread only (the writer or, in virtual time, the
  // thread that steps the loop)
  std::size_t Pump();

  RecorderCounters counters() const;
  // the last I/O error (empty when none); cleared by reading. It names the file and the cause
  // ("<path>.partial: cannot write the recording: no space left on the disk (ENOSPC); ..."); the
  // rows written before the error stay in the .partial file, whole rows only
  std::string TakeError();
  // the final path of the last recording published
  std::string last_file() const;

  // -- servo thread -------------------------------------------------------------------------------
  void OnTick(const RecordSample& sample);
  // a recording is open as seen by the servo thread (for the snapshot)
  bool recording_in_loop() const { return loop_recording_; }

 private:
  // clang-format off
  enum class ItemKind : std::uint8_t { kSample, kBegin, kEnd };
  struct Item {
    ItemKind kind = ItemKind::kSample;
    std::uint64_t generation = 0;      // kBegin: the StartFile request, 0 = started by the button
    RecordSample sample;
  };
  // clang-format on

  void Handle(const Item& item);
  void OpenFile(const std::string& path);
  void FlushRows(bool force);   // write the formatted rows when the flush period has passed (or force)
  void CloseFile(bool publish); // flush, fsync, close and (publish) rename to the final name
  // a write to the open file failed after `written` bytes of rows_: keep its whole rows, Fail
  void FailWrite(int error_number, std::size_t written);
  void Fail(const std::string& message);
  void WriterMain();

  RecorderOptions options_;
  SpscRing<Item> ring_;

  // requests from the application to the servo thread: (generation << 1) | start
  std::atomic<std::uint64_t> request_{0};
  std::atomic<bool> button_armed_{false};

  // servo-thread state
  std::uint64_t loop_seen_request_ = 0;
  bool loop_recording_ = false;
  bool loop_button_was_down_ = false;
  std::uint64_t loop_generation_ = 0;    // request that opened the current recording, 0 = button
  double loop_t0_s_ = 0.0;
  std::atomic<std::uint64_t> dropped_{0};

  // shared between the application and the writer (not the servo thread)
  mutable std::mutex mutex_;
  std::uint64_t next_generation_ = 0;
  std::unordered_map<std::uint64_t, std::string> paths_;  // StartFile generation -> path
  std::string button_folder_;
  int button_index_ = 1;
  std::string error_;
  std::string last_file_;
  RecorderCounters counters_;

  // writer state (one thread at a time)
  int fd_ = -1;
  std::string path_;          // final name of the open recording
  std::string partial_path_;  // what is being written
  std::string rows_;          // formatted rows not yet written
  std::uint64_t pending_rows_ = 0;  // rows formatted since the last counter update
  off_t file_bytes_ = 0;      // bytes of whole rows in the open file (a failed write is cut back to it)
  bool failed_ = false;       // the current recording failed: its samples are counted as unwritten
  std::int64_t last_flush_ns_ = 0;
  std::mutex pump_mutex_;     // Pump from the writer thread vs. the destructor's final drain

  std::thread writer_;
  std::atomic<bool> writer_stop_{false};
};

}  // namespace hst::dev
