#include "ui/device_session.h"

#include "core/error.h"
#include "devices/device_factory.h"

namespace hst::ui {

DeviceSession::DeviceSession() = default;

DeviceSession::~DeviceSession() { Disconnect(); }

bool DeviceSession::Connect(const std::string& spec, const DeviceSessionOptions& options, std::string* error) {
  Disconnect();
  dev::DeviceFactoryOptions factory;
  factory.assets_dir = options.assets_dir;
  factory.seed = options.seed;
  std::unique_ptr<dev::HapticDevice> device;
  try {
    device = dev::MakeDevice(spec, factory);
  } catch (const core::InputError& e) {
    *error = e.what();
    return false;
  }
  if (!device->Open(error)) return false;

  dev::ServoConfig config;
  config.enabled_at_start = options.forces_enabled;
  config.safety.user_cap_N = options.force_cap_N;
  // virtual time: the UI may not drain every tick before the next frame, so keep a frame's worth
  // and more; real time: 2 s of history as usual
  config.snapshot_capacity = 4096;
  dev::RecorderOptions recorder_options;
  recorder_options.writer_thread = options.realtime;
  auto recorder = std::make_unique<dev::Recorder>(recorder_options);
  auto loop = std::make_unique<dev::ServoLoop>(*device, config);
  loop->AttachRecorder(recorder.get());
  warning_.clear();
  if (options.realtime && !loop->Start(error, &warning_)) {
    loop.reset();
    device->Close();
    return false;
  }
  spec_ = device->Spec();
  device_ = std::move(device);
  recorder_ = std::move(recorder);
  loop_ = std::move(loop);
  spec_string_ = spec;
  realtime_ = options.realtime;
  owed_s_ = 0.0;
  latest_ = {};
  snapshots_.clear();
  return true;
}

void DeviceSession::Disconnect() {
  if (!loop_) return;
  // the loop writes zero force on the way out; then the recorder publishes what it has
  loop_->Stop();
  loop_.reset();
  if (recorder_) {
    recorder_->Stop();
    if (!realtime_) recorder_->Pump();
    recorder_->StopWriterThread();
    recorder_.reset();
  }
  device_->Close();
  device_.reset();
  spec_string_.clear();
  latest_ = {};
  snapshots_.clear();
}

void DeviceSession::Advance(double dt_s) {
  snapshots_.clear();
  if (!loop_) return;
  if (!realtime_) {
    const double period = loop_->config().period_s;
    owed_s_ += dt_s;
    // ticks in small batches so the snapshot ring never overflows between drains
    long steps = 0;
    while (owed_s_ >= period * 0.5) {
      loop_->Step(period);
      owed_s_ -= period;
      if (++steps % 1024 == 0) loop_->DrainSnapshots(&snapshots_);
    }
    recorder_->Pump();
  }
  loop_->DrainSnapshots(&snapshots_);
  loop_->Latest(&latest_);
}

bool DeviceSession::Send(const dev::ServoCommand& command) { return loop_ && loop_->Send(command); }

bool DeviceSession::Replay(core::ReferenceTrajectory path) {
  if (!loop_ || !loop_->SetTrajectory(std::move(path))) return false;
  return loop_->Send(dev::ServoCommand::StartGuidance(core::GuidanceOptions{}));
}

}  // namespace hst::ui
