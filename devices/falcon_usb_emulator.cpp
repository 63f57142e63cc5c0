#include "devices/falcon_usb_emulator.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "devices/falcon_firmware.h"
#include "devices/falcon_kinematics.h"
#include "devices/ftdi_setup.h"

namespace hst::dev {
namespace {

constexpr double kTickS = 0.001;                 // one packet = one millisecond of model time
constexpr double kPullOutZ_m = 0.172;            // where the simulated user pulls the grip to
constexpr double kIndexZ_m = 0.160;              // grip depth at which the index marks trip
constexpr std::uint16_t kBaud9600 = 0x4138;
constexpr std::uint16_t kBaudBoot = 0x15;
constexpr std::uint16_t kBaudNormal = 0x2;

double SmoothStep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

}  // namespace

FalconUsbEmulator::FalconUsbEmulator(FalconEmulatorOptions options)
    : options_(options), firmware_running_(options.firmware_running), silent_left_(options.silent_handshakes),
      p_N_m_(options.hand_p_N_m) {
  index_theta_rad_ = FalconInverseKinematics(Eigen::Vector3d(0, 0, kIndexZ_m)).arm[0].theta1_rad;
  if (firmware_running_) baud_divisor_ = kBaudNormal;
}

int FalconUsbEmulator::Open(int index) {
  if (unplugged_) return kUsbErrorNotFound;
  if (index < 0 || index >= options_.devices) return kUsbErrorNotFound;
  if (options_.permission_denied) return kUsbErrorAccess;
  if (open_) return kUsbErrorBusy;
  open_ = true;
  return kUsbOk;
}

void FalconUsbEmulator::Close() { open_ = false; }

int FalconUsbEmulator::ControlTransfer(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                                       std::uint16_t, std::uint8_t*, std::uint16_t, unsigned) {
  if (unplugged_ || !open_) return kUsbErrorNoDevice;
  if (request_type != kFtdiRequestTypeOut) return kUsbErrorPipe;
  switch (request) {
    case kFtdiReset:
      if (value == 1) out_.clear();  // purge what waits for the host
      break;
    case kFtdiSetBaudRate:
      baud_divisor_ = value;
      // the upload is over when the host switches to the normal rate: the image starts running
      if (value == kBaudNormal && boot_ == Boot::kUploading) {
        firmware_running_ = !image_.empty();
        boot_ = Boot::kOff;
      }
      break;
    case kFtdiModemCtrl:
      if (value == 0x0101) {  // DTR high resets the DSP into its boot loader
        firmware_running_ = false;
        boot_ = Boot::kAwaitHandshake;
        image_.clear();
        out_.clear();
        ++upload_attempts_;
        homed_ = false;
        homed_bits_ = 0;
      }
      break;
    default:
      break;
  }
  return 0;
}

int FalconUsbEmulator::BulkWrite(const std::uint8_t* data, int length, int* transferred, unsigned) {
  *transferred = 0;
  if (options_.unplug_after_packets >= 0 && command_packets_ >= options_.unplug_after_packets) unplugged_ = true;
  if (unplugged_ || !open_) return kUsbErrorNoDevice;
  *transferred = length;
  const std::span<const std::uint8_t> bytes(data, static_cast<std::size_t>(length));
  switch (boot_) {
    case Boot::kAwaitHandshake:
      if (baud_divisor_ == kBaud9600 && std::equal(bytes.begin(), bytes.end(), kBootHandshakeSend.begin(),
                                                   kBootHandshakeSend.end())) {
        if (silent_left_ > 0) {
          --silent_left_;
        } else {
          out_.insert(out_.end(), kBootHandshakeReply.begin() + 1, kBootHandshakeReply.end());  // Linux form
          boot_ = Boot::kAwaitAutobaud;
        }
      }
      break;
    case Boot::kAwaitAutobaud:
      if (baud_divisor_ == kBaudBoot && length == 1 && data[0] == kBootAutobaudByte) {
        out_.push_back(kBootAutobaudByte);
        boot_ = Boot::kUploading;
      }
      break;
    case Boot::kUploading:
      for (std::uint8_t b : bytes) {
        const bool corrupt = upload_attempts_ <= options_.corrupt_echo_attempts && image_.size() == 10;
        out_.push_back(corrupt ? static_cast<std::uint8_t>(b ^ 0x5a) : b);
        image_.push_back(b);
      }
      break;
    case Boot::kOff:
      if (firmware_running_ && baud_divisor_ == kBaudNormal && length == static_cast<int>(kFalconPacketSize)) {
        FalconCommand command;
        if (DecodeCommand(bytes, &command).ok()) AnswerCommand(command);
      }
      break;
  }
  return kUsbOk;
}

int FalconUsbEmulator::BulkRead(std::uint8_t* data, int capacity, int* transferred, unsigned) {
  *transferred = 0;
  if (unplugged_ || !open_) return kUsbErrorNoDevice;
  if (capacity < 2) return kUsbErrorOverflow;
  data[0] = 0x31;  // FTDI modem status
  data[1] = 0x60;  // FTDI line status
  const int room = std::min(capacity, kFtdiUsbPacketSize) - 2;
  int n = 0;
  while (n < room && !out_.empty()) {
    data[2 + n++] = out_.front();
    out_.pop_front();
  }
  *transferred = 2 + n;
  return kUsbOk;
}

Eigen::Vector3d FalconUsbEmulator::HandTarget() {
  const bool gesture = last_command_.homing_mode && options_.user_homes && !homed_;
  if (!gesture) {
    gesture_tick_ = -1;
    return options_.hand_p_N_m;
  }
  gesture_tick_ = (gesture_tick_ + 1) % std::max(2, options_.homing_gesture_packets);
  const double phase = static_cast<double>(gesture_tick_) / std::max(2, options_.homing_gesture_packets);
  const Eigen::Vector3d out(0.0, 0.0, kPullOutZ_m);
  const double s = phase < 0.5 ? SmoothStep(2 * phase) : SmoothStep(2 * (1 - phase));
  return options_.hand_p_N_m + s * (out - options_.hand_p_N_m);
}

void FalconUsbEmulator::AnswerCommand(const FalconCommand& command) {
  ++command_packets_;
  last_command_ = command;

  // the motors push the grip: solve J^T F = tau for the force they produce
  const double sign = options_.reversed_motors ? 1.0 : -1.0;
  const Eigen::Vector3d tau(sign * command.motor[0] / kFalconMotorCommandPerNm, sign * command.motor[1] / kFalconMotorCommandPerNm,
                            sign * command.motor[2] / kFalconMotorCommandPerNm);
  Eigen::Matrix3d J;
  f_motor_N_N_.setZero();
  if (FalconJacobian(p_N_m_, &J)) f_motor_N_N_ = J.transpose().fullPivLu().solve(tau);

  // the grip, held by the hand
  const Eigen::Vector3d hand = HandTarget();
  const Eigen::Vector3d f = f_motor_N_N_ + options_.hand_stiffness_N_per_m * (hand - p_N_m_) -
                            options_.hand_damping_Ns_per_m * v_N_m_per_s_;
  v_N_m_per_s_ += f / options_.grip_mass_kg * kTickS;
  const Eigen::Vector3d next = p_N_m_ + v_N_m_per_s_ * kTickS;
  if (FalconInverseKinematics(next).reachable) {
    p_N_m_ = next;
  } else {
    v_N_m_per_s_.setZero();  // a mechanical stop
  }

  const FalconIk ik = FalconInverseKinematics(p_N_m_);
  FalconReport report;
  for (int i = 0; i < 3; ++i) {
    if (command.homing_mode && !homed_ && ik.arm[i].theta1_rad > index_theta_rad_) homed_bits_ |= 1u << i;
  }
  if (homed_bits_ == kFalconAllHomed) homed_ = true;
  for (int i = 0; i < 3; ++i) {
    std::int32_t counts = FalconThetaToEncoder(ik.arm[i].theta1_rad);
    if (!homed_) counts += options_.unhomed_offset_counts;
    report.encoders[i] = static_cast<std::int16_t>(std::clamp<std::int32_t>(counts, -32768, 32767));
  }
  report.buttons = options_.buttons;
  report.homing_status = command.homing_mode ? homed_bits_ : 0;

  FalconPacket packet = EncodeReport(report);
  if (options_.corrupt_every > 0 && command_packets_ % options_.corrupt_every == 0) packet[5] = '@';
  out_.insert(out_.end(), packet.begin(), packet.end());
}

}  // namespace hst::dev
