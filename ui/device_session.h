// One connected haptic device as the app uses it: the device, its 1 kHz servo loop and the
// recorder tapping the loop, opened and closed together. Shared by teacher and trainee mode.
//
// Two clocks, chosen at Connect:
//   real time     the servo loop runs on its own thread at 1 kHz; Advance only collects what the
//                 loop published (the loop never waits for a frame); the recorder has its writer
//                 thread. The interactive window app uses this.
//   virtual time  Advance(dt) runs the ticks that cover dt on the calling (UI) thread and pumps
//                 the recorder; deterministic, so scripted sessions and screenshots repeat exactly.
// Everything is called from the UI thread (the loop's SPSC rings have one producer, one consumer).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "devices/haptic_device.h"
#include "devices/recorder.h"
#include "devices/servo_loop.h"
#include "devices/servo_types.h"

namespace hst::ui {

// clang-format off
struct DeviceSessionOptions {
  std::string assets_dir;                    // gestures/ for sim:expert:<gesture>
  bool realtime = false;                     // servo thread (true) or virtual time (false)
  bool forces_enabled = true;                // false: connect with forces off (after a force-off)
  double force_cap_N = 4.0;                  // the user's cap
  std::uint64_t seed = 1;                    // the scripted expert's and novices' variability
};
// clang-format on

class DeviceSession {
 public:
  DeviceSession();
  ~DeviceSession();  // disconnects
  DeviceSession(const DeviceSession&) = delete;
  DeviceSession& operator=(const DeviceSession&) = delete;

  // open `spec` (devices/device_factory.h) and start its loop; false with *error when the spec is
  // unknown or the device does not open. A connected device is closed first.
  bool Connect(const std::string& spec, const DeviceSessionOptions& options, std::string* error);
  // stop the loop (zero force), finish any recording, close the device; safe to call twice
  void Disconnect();
  bool connected() const { return device_ != nullptr; }

  // hand the open device to another loop owner (a trainee session's runner on its worker thread):
  // this loop stops with zero force and the device stays open; until Reclaim, Advance collects
  // nothing and Send refuses. nullptr when not connected, already lent, or a recording is open.
  dev::HapticDevice* Lend();
  // take the lent device back and start a fresh loop (forces on or off, the user's cap); false
  // with *error when the loop does not start (the device is closed then)
  bool Reclaim(bool forces_enabled, double force_cap_N, std::string* error);
  bool lent() const { return device_ != nullptr && loop_ == nullptr; }

  // virtual time: run the ticks covering dt_s; both clocks: collect the loop's snapshots since the
  // last call (snapshots()) and the newest one (latest())
  void Advance(double dt_s);
  const dev::ServoSnapshot& latest() const { return latest_; }
  const std::vector<dev::ServoSnapshot>& snapshots() const { return snapshots_; }

  // a command for the next tick; false when not connected or the queue is full
  bool Send(const dev::ServoCommand& command);
  // play a path back through the guidance controller (record-and-replay); false when not connected
  bool Replay(core::ReferenceTrajectory path);

  dev::Recorder* recorder() { return recorder_.get(); }
  const std::string& spec_string() const { return spec_string_; }
  const dev::DeviceSpec& spec() const { return spec_; }
  bool realtime() const { return realtime_; }
  // a warning from starting the loop (no SCHED_FIFO), empty when none
  const std::string& warning() const { return warning_; }

 private:
  // a fresh loop on device_ with the recorder attached, started when realtime_
  bool StartLoop(std::string* error);

  std::unique_ptr<dev::HapticDevice> device_;
  DeviceSessionOptions options_;
  std::unique_ptr<dev::Recorder> recorder_;
  std::unique_ptr<dev::ServoLoop> loop_;
  std::string spec_string_;
  dev::DeviceSpec spec_;
  bool realtime_ = false;
  double owed_s_ = 0.0;  // virtual time not yet stepped
  dev::ServoSnapshot latest_;
  std::vector<dev::ServoSnapshot> snapshots_;
  std::string warning_;
};

}  // namespace hst::ui
