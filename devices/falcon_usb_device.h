// The real Novint Falcon over USB (libusb-1.0), a HapticDevice.
//
//   FalconUsbDevice falcon({.index = 0, .firmware_path = "/path/to/nvent_firmware.bin"});
//   std::string error;
//   if (!falcon.Open(&error)) { ... error is a sentence for the user ... }
//   DeviceState s;
//   while (running) {                      // the servo loop, 1 kHz
//     falcon.Read(&s);                     // health kHoming until the user has homed the grip
//     falcon.WriteForce(f_D_N);            // ignored (zero sent) unless health == kOk
//   }
//   falcon.Close();                        // zero force, LEDs off
//
// Open finds the index-th Falcon (VID 0x0403, PID 0xCB48), uploads the firmware when none runs
// (from options.firmware_path, with retries), and starts homing (red LED; the user pulls the
// grip out and pushes it in; green LED once homed). Read sends the pending command packet,
// reads the reply, decodes it strictly and computes the position by forward kinematics;
// WriteForce turns a force into motor commands (J^T F, clamped to int16 keeping direction).
// An unplug (LIBUSB_ERROR_NO_DEVICE), a timed-out transfer or `max_failed_loops` I/O loops in a
// row without a valid reply put the device in kFault with a reason, and no force is sent again
// until it is reopened. Positions and forces are in the project frame D (devices/falcon_frames.h).
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "devices/falcon_homing.h"
#include "devices/falcon_packet.h"
#include "devices/haptic_device.h"

namespace hst::dev {

class UsbTransport;

// clang-format off
struct FalconUsbOptions {
  int index = 0;                             // which Falcon, in USB enumeration order
  std::string firmware_path;                 // Novint firmware image; needed when none runs yet
                                             // (empty: $HST_FALCON_FIRMWARE, for device strings)
  int firmware_attempts = 10;                // upload attempts (each closes and reopens)
  double homing_settle_s = 0.5;              // homed this long before forces are allowed
  unsigned io_timeout_ms = 50;               // per transfer in the servo loop; a timeout is a fault
  int max_failed_loops = 50;                 // I/O loops in a row without a valid reply -> fault
  double velocity_cutoff_Hz = 40.0;          // low-pass on the finite-difference velocity
};

enum class FalconFirmwareState { kUnknown, kRunning, kNotLoaded };

struct FalconUsbInfo {
  int index = 0;                             // for FalconUsbOptions::index and "falcon:<index>"
  int bus = 0;
  int address = 0;
  std::string port_path;                     // "1-4.2"
  bool permissions_ok = false;               // could be opened by this user
  FalconFirmwareState firmware = FalconFirmwareState::kUnknown;
  std::string note;                          // what stopped a check, or what to do next
};

// the last I/O loop, for diagnostics (bring-up, `falcon` CLI)
struct FalconIoStats {
  std::uint64_t loops = 0;                   // Read calls that did I/O
  std::uint64_t reports = 0;                 // valid replies decoded
  std::uint64_t bad_frames = 0;              // rejected frames (resynchronised)
  std::uint64_t fk_failures = 0;             // replies whose position did not converge
  int consecutive_failures = 0;
  FalconReport last_report;
  std::array<std::int16_t, 3> last_motor{};  // motor commands in the last packet sent
  bool last_saturated = false;               // the last force had to be scaled to fit int16
  int last_fk_iterations = 0;
};
// clang-format on

class FalconUsbDevice : public HapticDevice {
 public:
  explicit FalconUsbDevice(FalconUsbOptions options);
  // with another transport: the emulator (`--simulate`) or a test fake
  FalconUsbDevice(FalconUsbOptions options, std::unique_ptr<UsbTransport> transport);
  ~FalconUsbDevice() override;
  FalconUsbDevice(const FalconUsbDevice&) = delete;
  FalconUsbDevice& operator=(const FalconUsbDevice&) = delete;

  bool Open(std::string* error) override;
  void Close() override;
  DeviceSpec Spec() const override;
  bool Read(DeviceState* state) override;
  void WriteForce(const Eigen::Vector3d& f_D_N) override;

  // LEDs shown once homed (kFalconLed* bits); before that the LEDs show the homing state.
  // Safe from any thread; the other accessors belong to the servo thread (or a stopped loop).
  void SetLeds(std::uint8_t leds) { user_leds_.store(leds, std::memory_order_relaxed); }
  FalconHomingState homing_state() const { return homing_.state(); }
  // what to tell the user about homing now
  const char* HomingPrompt() const { return homing_.Prompt(); }
  const FalconIoStats& stats() const { return stats_; }
  // lines logged by Open (firmware attempts); not touched by Read/WriteForce
  const std::vector<std::string>& open_log() const { return open_log_; }
  bool firmware_was_uploaded() const { return firmware_uploaded_; }

 private:
  FalconUsbOptions options_;
  std::unique_ptr<UsbTransport> usb_;
  FalconHoming homing_;
  FalconStreamDecoder decoder_;
  FalconIoStats stats_;
  std::vector<std::string> open_log_;
  bool firmware_uploaded_ = false;

  DeviceHealth health_ = DeviceHealth::kClosed;
  const char* fault_reason_ = "";
  std::chrono::steady_clock::time_point t0_;
  double t_s_ = 0.0;
  bool have_position_ = false;
  Eigen::Vector3d p_N_m_ = Eigen::Vector3d::Zero();   // last converged position, frame N
  Eigen::Vector3d p_D_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_D_m_per_s_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d J_m_per_rad_ = Eigen::Matrix3d::Zero();  // at p_N_m_
  bool have_jacobian_ = false;
  std::array<std::int16_t, 3> pending_motor_{};       // sent by the next Read
  std::atomic<std::uint8_t> user_leds_{kFalconLedGreen};

  double Now() const;
  bool ExchangePacket(FalconReport* report);
  void Fault(const char* reason, bool device_gone);
  void SendIdle(bool homing_mode);
};

// the Falcons on the USB bus, with whether this user may open them and whether firmware runs
// (found by opening each free one briefly: zero-force packets only). An empty list with a
// non-empty *error means USB could not be searched at all.
std::vector<FalconUsbInfo> ListFalcons(std::string* error);

const char* FalconFirmwareStateName(FalconFirmwareState state);

}  // namespace hst::dev
