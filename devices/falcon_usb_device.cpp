#include "devices/falcon_usb_device.h"

#include <cmath>
#include <cstdlib>

#include "devices/falcon_firmware.h"
#include "devices/falcon_frames.h"
#include "devices/falcon_kinematics.h"
#include "devices/ftdi_setup.h"
#include "devices/libusb_transport.h"
#include "devices/usb_transport.h"

namespace hst::dev {
namespace {

constexpr unsigned kSetupTimeoutMs = 1000;
constexpr int kReadsPerLoop = 4;            // status-only reads allowed before a loop counts as failed
constexpr double kMaxForceN = 8.0;          // CHAI3D's Falcon ceiling; the servo loop caps lower
constexpr double kPlausibleRange_m = 0.12;  // |p_D| beyond this on any axis: not a real pose

const char* kReasonUnplugged = "the Falcon was unplugged (USB: no device)";
const char* kReasonWriteTimeout = "a USB write to the Falcon timed out";
const char* kReasonReadTimeout = "a USB read from the Falcon timed out";
const char* kReasonIoFailing = "USB transfers to the Falcon keep failing";
const char* kReasonSilent = "the Falcon stopped answering (no valid packet in many I/O loops)";
const char* kReasonPosition = "the Falcon's encoders give no valid position (forward kinematics fails)";

std::string OpenErrorText(int status, int index) {
  const std::string which = "the Falcon at index " + std::to_string(index) + " (USB 0403:cb48)";
  switch (status) {
    case kUsbErrorNotFound:
      return "no Novint Falcon found at index " + std::to_string(index) +
             " (USB 0403:cb48): plug it in (USB cable and its power supply); `skilltrainer-cli falcon probe` lists "
             "what is connected";
    case kUsbErrorAccess:
      return "permission denied opening " + which +
             ": install the udev rule assets/udev/40-novint-falcon.rules (README, 'Using a real Falcon'), then "
             "unplug and replug the Falcon";
    case kUsbErrorBusy:
      return which + " is in use by another program (or bound by the ftdi_sio kernel driver): close it and retry";
    default:
      return "could not open " + which + ": " + UsbStatusName(status) + " (is USB available on this machine?)";
  }
}

}  // namespace

const char* FalconFirmwareStateName(FalconFirmwareState state) {
  switch (state) {
    case FalconFirmwareState::kUnknown: return "unknown";
    case FalconFirmwareState::kRunning: return "running";
    case FalconFirmwareState::kNotLoaded: return "not loaded";
  }
  return "unknown";
}

FalconUsbDevice::FalconUsbDevice(FalconUsbOptions options)
    : FalconUsbDevice(std::move(options), std::make_unique<LibusbTransport>()) {}

FalconUsbDevice::FalconUsbDevice(FalconUsbOptions options, std::unique_ptr<UsbTransport> transport)
    : options_(std::move(options)), usb_(std::move(transport)), homing_(options_.homing_settle_s) {}

FalconUsbDevice::~FalconUsbDevice() { Close(); }

double FalconUsbDevice::Now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

DeviceSpec FalconUsbDevice::Spec() const {
  DeviceSpec spec;
  spec.name = "Novint Falcon (USB " + std::to_string(options_.index) + ")";
  spec.workspace_min_D_m = Eigen::Vector3d::Constant(-kFalconWorkspaceHalfWidth_m);
  spec.workspace_max_D_m = Eigen::Vector3d::Constant(kFalconWorkspaceHalfWidth_m);
  spec.max_force_N = kMaxForceN;
  spec.max_stiffness_N_per_m = 3000.0;
  spec.max_damping_Ns_per_m = 20.0;
  spec.nominal_rate_Hz = 1000.0;
  return spec;
}

bool FalconUsbDevice::Open(std::string* error) {
  Close();
  open_log_.clear();
  firmware_uploaded_ = false;
  decoder_.Reset();
  stats_ = FalconIoStats{};
  have_position_ = have_jacobian_ = false;
  pending_motor_ = {};
  fault_reason_ = "";
  v_D_m_per_s_.setZero();
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    usb_->Close();
    return false;
  };

  int rc = usb_->Open(options_.index);
  if (rc < 0) return fail(OpenErrorText(rc, options_.index));
  std::string setup_error;
  if (RunFtdiSequence(*usb_, FtdiOpenSequence(), kSetupTimeoutMs, &setup_error) < 0 ||
      RunFtdiSequence(*usb_, FtdiNormalModeSequence(), kSetupTimeoutMs, &setup_error) < 0) {
    return fail("the Falcon's USB chip rejected its set-up: " + setup_error);
  }

  const FirmwareProbeResult probe = ProbeFalconFirmware(*usb_);
  if (probe.usb_status == kUsbErrorNoDevice) return fail(kReasonUnplugged);
  if (!probe.running) {
    open_log_.push_back("no firmware running: it has to be uploaded");
    // a device string like "falcon:0" carries no path: the environment can supply one
    std::string path = options_.firmware_path;
    if (path.empty()) {
      const char* env = std::getenv("HST_FALCON_FIRMWARE");
      if (env) path = env;
    }
    if (path.empty()) {
      return fail(
          "the Falcon has no firmware running (it needs an upload after every power-up): give the firmware file with "
          "--firmware FILE or the environment variable HST_FALCON_FIRMWARE. It comes with Novint's Falcon driver/SDK "
          "or libnifalcon's firmware/ folder (e.g. nvent_firmware.bin); this project does not ship it");
    }
    std::vector<std::uint8_t> image;
    std::string file_error;
    if (!ReadFirmwareFile(path, &image, &file_error)) return fail(file_error);
    FirmwareUploadOptions upload;
    upload.attempts = options_.firmware_attempts;
    const FirmwareUploadResult result = UploadFalconFirmware(
        *usb_, options_.index, image, upload, [this](const std::string& line) { open_log_.push_back(line); });
    if (!result.ok) {
      std::string advice =
          result.device_lost ? "" : ". Unplug the Falcon's power and USB, plug them back in (a direct USB port), and retry";
      return fail(result.error + advice);
    }
    firmware_uploaded_ = true;
  } else {
    open_log_.push_back("firmware already running");
  }

  t0_ = std::chrono::steady_clock::now();
  t_s_ = 0.0;
  homing_.Reset();
  homing_.Start(0.0);
  health_ = DeviceHealth::kHoming;
  return true;
}

void FalconUsbDevice::SendIdle(bool homing_mode) {
  FalconCommand idle;
  idle.homing_mode = homing_mode;
  const FalconPacket packet = EncodeCommand(idle);
  int sent = 0;
  if (usb_->BulkWrite(packet.data(), static_cast<int>(packet.size()), &sent, options_.io_timeout_ms) < 0) return;
  std::uint8_t raw[kFtdiUsbPacketSize];
  int got = 0;
  usb_->BulkRead(raw, kFtdiUsbPacketSize, &got, options_.io_timeout_ms);
}

void FalconUsbDevice::Close() {
  if (health_ == DeviceHealth::kClosed) return;
  // zero force and LEDs off before letting go, unless the device is gone
  if (usb_->IsOpen() && fault_reason_ != kReasonUnplugged) {
    SendIdle(false);
    SendIdle(false);
  }
  usb_->Close();
  pending_motor_ = {};
  homing_.Reset();
  health_ = DeviceHealth::kClosed;
}

void FalconUsbDevice::Fault(const char* reason, bool device_gone) {
  health_ = DeviceHealth::kFault;
  fault_reason_ = reason;
  pending_motor_ = {};
  // best effort: if the device is still there, tell it zero force at once
  if (!device_gone) SendIdle(false);
}

bool FalconUsbDevice::ExchangePacket(FalconReport* report) {
  ++stats_.loops;
  FalconCommand command;
  const bool forces = homing_.ForcesAllowed();
  if (forces) command.motor = pending_motor_;
  command.leds = forces ? user_leds_.load(std::memory_order_relaxed) : homing_.Leds();
  command.homing_mode = homing_.HomingBit();
  const FalconPacket packet = EncodeCommand(command);
  stats_.last_motor = command.motor;

  const auto failed_loop = [&](const char* reason) {
    if (++stats_.consecutive_failures >= options_.max_failed_loops) Fault(reason, false);
    return false;
  };

  int sent = 0;
  int rc = usb_->BulkWrite(packet.data(), static_cast<int>(packet.size()), &sent, options_.io_timeout_ms);
  if (rc == kUsbErrorNoDevice) {
    Fault(kReasonUnplugged, true);
    return false;
  }
  if (rc == kUsbErrorTimeout) {
    Fault(kReasonWriteTimeout, false);
    return false;
  }
  if (rc < 0 || sent != static_cast<int>(packet.size())) return failed_loop(kReasonIoFailing);

  std::uint8_t raw[kFtdiUsbPacketSize];
  for (int r = 0; r < kReadsPerLoop; ++r) {
    int got = 0;
    rc = usb_->BulkRead(raw, kFtdiUsbPacketSize, &got, options_.io_timeout_ms);
    if (rc == kUsbErrorNoDevice) {
      Fault(kReasonUnplugged, true);
      return false;
    }
    if (rc == kUsbErrorTimeout) {
      Fault(kReasonReadTimeout, false);
      return false;
    }
    if (rc < 0) return failed_loop(kReasonIoFailing);
    decoder_.FeedUsbRead(std::span<const std::uint8_t>(raw, static_cast<std::size_t>(got > 0 ? got : 0)));
    bool found = false;
    FalconStreamEvent event;
    // a backlog may hold several replies: the newest wins
    while (decoder_.Next(&event)) {
      if (event.kind == FalconStreamEvent::Kind::kReport) {
        *report = event.report;
        found = true;
        ++stats_.reports;
      } else if (event.kind == FalconStreamEvent::Kind::kBadFrame) {
        ++stats_.bad_frames;
      }
    }
    if (found) {
      stats_.last_report = *report;
      return true;
    }
  }
  return failed_loop(kReasonSilent);
}

bool FalconUsbDevice::Read(DeviceState* state) {
  const auto report_health = [&](bool fresh) {
    state->health = health_;
    state->fault_reason = health_ == DeviceHealth::kFault ? fault_reason_ : "";
    return fresh;
  };
  if (health_ == DeviceHealth::kClosed || health_ == DeviceHealth::kFault) return report_health(false);

  const double t = Now();
  FalconReport report;
  if (!ExchangePacket(&report)) {
    if (health_ != DeviceHealth::kFault) health_ = homing_.ForcesAllowed() ? DeviceHealth::kOk : DeviceHealth::kHoming;
    return report_health(false);
  }

  // the homed transition resets the encoders' zero: the old position estimate is worthless
  if (homing_.Update(report.homing_status, t)) {
    have_position_ = false;
    have_jacobian_ = false;
  }

  const Eigen::Vector3d theta = FalconEncodersToTheta(report.encoders);
  FalconFk fk = FalconForwardKinematics(theta, have_position_ ? p_N_m_ : kFalconWorkspaceCentre_N_m);
  if (!fk.converged && have_position_) fk = FalconForwardKinematics(theta, kFalconWorkspaceCentre_N_m);
  stats_.last_fk_iterations = fk.iterations;
  const Eigen::Vector3d p_D = FalconPositionNToD(fk.p_N_m);
  const bool plausible = fk.converged && (p_D.cwiseAbs().array() < kPlausibleRange_m).all();
  if (!plausible) {
    ++stats_.fk_failures;
    have_jacobian_ = false;  // no forces from a position we cannot trust
    pending_motor_ = {};
    if (++stats_.consecutive_failures >= options_.max_failed_loops) Fault(kReasonPosition, false);
    if (health_ != DeviceHealth::kFault) health_ = homing_.ForcesAllowed() ? DeviceHealth::kOk : DeviceHealth::kHoming;
    return report_health(false);
  }
  stats_.consecutive_failures = 0;

  // velocity: finite difference, first-order low-pass
  const double dt = t - t_s_;
  if (have_position_ && dt > 0.0) {
    const double tau = 1.0 / (2.0 * 3.14159265358979323846 * options_.velocity_cutoff_Hz);
    const double alpha = dt / (dt + tau);
    v_D_m_per_s_ += alpha * ((p_D - p_D_m_) / dt - v_D_m_per_s_);
  } else {
    v_D_m_per_s_.setZero();
  }
  p_N_m_ = fk.p_N_m;
  p_D_m_ = p_D;
  t_s_ = t;
  have_position_ = true;
  have_jacobian_ = FalconJacobian(p_N_m_, &J_m_per_rad_);
  health_ = homing_.ForcesAllowed() ? DeviceHealth::kOk : DeviceHealth::kHoming;

  state->t_s = t;
  state->p_D_m = p_D_m_;
  state->v_D_m_per_s = v_D_m_per_s_;
  state->buttons = report.buttons;
  return report_health(true);
}

void FalconUsbDevice::WriteForce(const Eigen::Vector3d& f_D_N) {
  if (health_ != DeviceHealth::kOk || !have_jacobian_ || !f_D_N.allFinite()) {
    pending_motor_ = {};
    return;
  }
  // last line of defence; the servo loop has normally capped the force already
  Eigen::Vector3d f = f_D_N;
  const double norm = f.norm();
  if (norm > kMaxForceN) f *= kMaxForceN / norm;
  const FalconMotorCommands m = FalconMotorCommandsFromTorques(FalconTorques(J_m_per_rad_, FalconVectorDToN(f)));
  pending_motor_ = m.command;
  stats_.last_saturated = m.saturated;
}

std::vector<FalconUsbInfo> ListFalcons(std::string* error) {
  std::vector<FalconUsbInfo> falcons;
  LibusbTransport usb;
  if (usb.init_status() != 0) {
    if (error) {
      *error = std::string("libusb could not start (") + UsbStatusName(usb.init_status()) +
               "): no USB access on this machine (a container without /dev/bus/usb?)";
    }
    return falcons;
  }
  std::vector<UsbFalconLocation> found;
  const int rc = usb.Enumerate(&found);
  if (rc < 0) {
    if (error) *error = std::string("could not list USB devices: ") + UsbStatusName(rc);
    return falcons;
  }
  for (std::size_t i = 0; i < found.size(); ++i) {
    FalconUsbInfo info;
    info.index = static_cast<int>(i);
    info.bus = found[i].bus;
    info.address = found[i].address;
    info.port_path = found[i].port_path;
    const int open = usb.Open(info.index);
    if (open == kUsbOk) {
      info.permissions_ok = true;
      std::string setup_error;
      if (RunFtdiSequence(usb, FtdiOpenSequence(), kSetupTimeoutMs, &setup_error) < 0 ||
          RunFtdiSequence(usb, FtdiNormalModeSequence(), kSetupTimeoutMs, &setup_error) < 0) {
        info.note = setup_error;
      } else {
        const FirmwareProbeResult probe = ProbeFalconFirmware(usb);
        info.firmware = probe.running ? FalconFirmwareState::kRunning : FalconFirmwareState::kNotLoaded;
        if (probe.usb_status < 0) info.note = std::string("firmware check stopped: ") + UsbStatusName(probe.usb_status);
      }
      usb.Close();
    } else if (open == kUsbErrorAccess) {
      info.note = "permission denied: install the udev rule (README, 'Using a real Falcon') and replug";
    } else if (open == kUsbErrorBusy) {
      info.permissions_ok = true;
      info.note = "in use by another program (or the ftdi_sio kernel driver)";
    } else {
      info.note = std::string("could not open: ") + UsbStatusName(open);
    }
    falcons.push_back(info);
  }
  return falcons;
}

}  // namespace hst::dev
