#include "app/cli/device_cli.h"

#include <chrono>
#include <stdexcept>
#include <thread>

#include "app/cli/cli_support.h"
#include "devices/replay_device.h"
#include "devices/simulated_falcon.h"

namespace hst::cli::device {

void AddDeviceOptions(CLI::App* sub, DeviceOptions* options) {
  sub->add_option("--device", options->spec, "device string (skilltrainer-cli devices lists them)")->required();
  sub->add_option("--assets", options->assets, "assets folder (gestures/ for sim:expert:<gesture>)")->capture_default_str();
  sub->add_option("--seed", options->seed, "seed of the scripted expert's or novice's draws")->capture_default_str();
  sub->add_option("--firmware", options->firmware, "a real Falcon's firmware file, when none runs yet");
  sub->add_flag("--realtime", options->realtime,
                "run a simulated device or replay on the 1 kHz real-time thread (default: virtual time, faster)");
}

std::unique_ptr<dev::HapticDevice> OpenDevice(const DeviceOptions& options, int performances) {
  dev::DeviceFactoryOptions factory;
  factory.assets_dir = options.assets;
  factory.seed = options.seed;
  factory.performances = performances;
  factory.firmware_path = options.firmware;
  std::unique_ptr<dev::HapticDevice> device = dev::MakeDevice(options.spec, factory);
  std::string error;
  if (!device->Open(&error)) throw std::runtime_error("device '" + options.spec + "' cannot open: " + error);
  return device;
}

bool RunsInRealTime(const dev::HapticDevice& device, const DeviceOptions& options) {
  const bool simulated = dynamic_cast<const dev::SimulatedFalcon*>(&device) != nullptr ||
                         dynamic_cast<const dev::ReplayDevice*>(&device) != nullptr;
  return !simulated || options.realtime;
}

LoopDriver::LoopDriver(dev::ServoLoop& loop, dev::Recorder* recorder, bool realtime)
    : loop_(loop), recorder_(recorder), realtime_(realtime) {
  if (!realtime_) return;
  std::string error;
  if (!loop_.Start(&error, &warning_)) throw std::runtime_error("the servo thread cannot start: " + error);
}

LoopDriver::~LoopDriver() { loop_.Stop(); }

bool LoopDriver::Advance(std::vector<dev::ServoSnapshot>* ticks) {
  ticks->clear();
  if (realtime_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  } else {
    loop_.Step(loop_.config().period_s);
    // the recorder's ring holds a minute of ticks: pumping every 20 ms of loop time is plenty
    if (recorder_ && ++pumps_ % 20 == 0) recorder_->Pump();
  }
  loop_.DrainSnapshots(ticks);
  if (ticks->empty()) return false;
  latest_ = ticks->back();
  return true;
}

void LoopDriver::Idle(double seconds) {
  std::vector<dev::ServoSnapshot> ticks;
  const double until = latest_.t_s + seconds;
  while (latest_.t_s < until) Advance(&ticks);
}

nlohmann::json LoopJson(const dev::ServoSnapshot& last, bool realtime, bool fifo) {
  return {{"time", realtime ? "real" : "virtual"},
          {"sched_fifo", fifo},
          {"ticks", last.stats.ticks},
          {"rate_Hz", last.stats.rate_Hz},
          {"period_error_p50_s", last.stats.period_error_p50_s},
          {"period_error_p99_s", last.stats.period_error_p99_s},
          {"period_error_max_s", last.stats.period_error_max_s},
          {"overruns", last.stats.overruns}};
}

std::string LoopLine(const dev::ServoSnapshot& last, bool realtime, bool fifo) {
  if (!realtime) {
    return "loop: virtual time, " + std::to_string(last.stats.ticks) + " ticks of 1 ms (period error is zero by construction)";
  }
  return "loop: real time" + std::string(fifo ? " (SCHED_FIFO)" : " (normal scheduling)") + ", " +
         std::to_string(last.stats.ticks) + " ticks, " + Fixed(last.stats.rate_Hz, 1) + " Hz, period error p50 " +
         Fixed(1e6 * last.stats.period_error_p50_s, 0) + " us, p99 " + Fixed(1e6 * last.stats.period_error_p99_s, 0) +
         " us, max " + Fixed(1e6 * last.stats.period_error_max_s, 0) + " us, " + std::to_string(last.stats.overruns) +
         " overruns";
}

}  // namespace hst::cli::device
