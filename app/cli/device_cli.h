// Shared pieces of `skilltrainer-cli devices | record | guide` (device_commands.cpp,
// record_command.cpp, guide_command.cpp): opening a device from its string and driving the
// servo loop in virtual or real time with the same code.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "devices/device_factory.h"
#include "devices/haptic_device.h"
#include "devices/recorder.h"
#include "devices/servo_loop.h"

namespace hst::cli::device {

// clang-format off
// the options every device command shares
struct DeviceOptions {
  std::string spec;                      // --device
  std::string assets = HST_ASSETS_DIR;   // --assets: where gestures/ is
  unsigned long long seed = 1;           // --seed: the scripted operators' draws
  std::string firmware;                  // --firmware: a real Falcon's firmware file
  bool realtime = false;                 // --realtime: run a simulated device on the real-time thread
};
// clang-format on

// --device (required), --assets, --seed, --firmware, --realtime
void AddDeviceOptions(CLI::App* sub, DeviceOptions* options);

// the device the options name, opened; `performances`: demonstrations a scripted expert prepares.
// InputError for a bad string, runtime_error with the device's sentence when it cannot open
std::unique_ptr<dev::HapticDevice> OpenDevice(const DeviceOptions& options, int performances);

// simulated devices and replays run in virtual time unless --realtime; a real Falcon always in real time
bool RunsInRealTime(const dev::HapticDevice& device, const DeviceOptions& options);

// runs a servo loop and its recorder tick by tick, in virtual time (Step on this thread, the
// recorder pumped here) or in real time (the servo thread; this thread sleeps ~1 ms per call)
class LoopDriver {
 public:
  // the recorder (may be null) must have been made with writer_thread == realtime
  LoopDriver(dev::ServoLoop& loop, dev::Recorder* recorder, bool realtime);
  ~LoopDriver();  // stops the servo thread
  LoopDriver(const LoopDriver&) = delete;
  LoopDriver& operator=(const LoopDriver&) = delete;

  // virtual time: one tick; real time: wait about 1 ms. Appends the ticks since the last call
  // to *ticks (cleared first) and returns the newest; false when no tick came
  bool Advance(std::vector<dev::ServoSnapshot>* ticks);
  // keep ticking for `seconds` of loop time
  void Idle(double seconds);
  bool realtime() const { return realtime_; }
  // the scheduling warning of the real-time thread (SCHED_FIFO refused), empty when none
  const std::string& warning() const { return warning_; }
  const dev::ServoSnapshot& latest() const { return latest_; }

 private:
  dev::ServoLoop& loop_;
  dev::Recorder* recorder_;
  bool realtime_;
  std::string warning_;
  dev::ServoSnapshot latest_;
  long pumps_ = 0;
};

// the loop statistics as JSON: mode, rate, period error p50/p99/max (s), overruns, scheduling
nlohmann::json LoopJson(const dev::ServoSnapshot& last, bool realtime, bool fifo);
// one line for people
std::string LoopLine(const dev::ServoSnapshot& last, bool realtime, bool fifo);

// record | guide, added to the app by RegisterDeviceCommands
void RegisterRecordCommand(CLI::App& app);
void RegisterGuideCommand(CLI::App& app);

}  // namespace hst::cli::device
