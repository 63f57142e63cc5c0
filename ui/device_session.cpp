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
  device_ = std::move(device);
  options_ = options;
  realtime_ = options.realtime;
  dev::RecorderOptions recorder_options;
  recorder_options.writer_thread = options.realtime;
  recorder_ = std::make_unique<dev::Recorder>(recorder_options);
  if (!StartLoop(error)) {
    recorder_->StopWriterThread();
    recorder_.reset();
    device_->Close();
    device_.reset();
    return false;
  }
  spec_ = device_->Spec();
  spec_string_ = spec;
  return true;
}

bool DeviceSession::StartLoop(std::string* error) {
  dev::ServoConfig config;
  config.enabled_at_start = options_.forces_enabled;
  config.safety.user_cap_N = options_.force_cap_N;
  // virtual time: the UI may not drain every tick before the next frame, so keep a frame's worth
  // and more; real time: 2 s of history as usual
  config.snapshot_capacity = 4096;
  auto loop = std::make_unique<dev::ServoLoop>(*device_, config);
  loop->AttachRecorder(recorder_.get());
  warning_.clear();
  if (options_.realtime && !loop->Start(error, &warning_)) return false;
  loop_ = std::move(loop);
  owed_s_ = 0.0;
  latest_ = {};
  snapshots_.clear();
  return true;
}

dev::HapticDevice* DeviceSession::Lend() {
  if (!loop_ || latest_.recording) return nullptr;
  loop_->Stop();
  loop_.reset();
  // a loop in virtual time has no thread whose exit writes zero force: write it here
  device_->WriteForce(Eigen::Vector3d::Zero());
  snapshots_.clear();
  return device_.get();
}

bool DeviceSession::Reclaim(bool forces_enabled, double force_cap_N, std::string* error) {
  if (!lent()) return connected();
  options_.forces_enabled = forces_enabled;
  options_.force_cap_N = force_cap_N;
  if (StartLoop(error)) return true;
  Disconnect();
  return false;
}

void DeviceSession::Disconnect() {
  if (!device_) return;
  // the loop writes zero force on the way out; then the recorder publishes what it has
  if (loop_) loop_->Stop();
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
