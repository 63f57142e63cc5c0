// A Novint Falcon on the other end of a UsbTransport, for `falcon bringup --simulate` and the
// device tests: it speaks the FTDI framing (2 status bytes per read), runs the boot loader
// (handshake, autobaud echo, firmware echo), and once "firmware" runs answers every 16-byte
// command packet with an encoder report from a small physical model: a grip of mass m pushed by
// the motor torques (F = J^-T tau) and held lightly by a simulated hand (spring-damper). The
// simulated user performs the homing gesture (pull out, push in) when asked.
//
// Faults a Falcon owner meets are injectable: silent boot-loader handshakes (firmware load
// needing retries), corrupted echoes, permission denied, corrupted reply packets, no homing
// gesture, and unplugging after a number of packets. One packet is one millisecond of model time.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <vector>

#include "devices/falcon_frames.h"
#include "devices/falcon_packet.h"
#include "devices/usb_transport.h"

namespace hst::dev {

// clang-format off
struct FalconEmulatorOptions {
  bool firmware_running = false;             // firmware already loaded (not power-cycled since)
  int devices = 1;                           // Falcons on the emulated bus
  bool permission_denied = false;            // Open answers LIBUSB_ERROR_ACCESS (no udev rule)
  int silent_handshakes = 0;                 // 0a 43 0d tries that get no answer
  int corrupt_echo_attempts = 0;             // upload attempts whose echo has one wrong byte
  long unplug_after_packets = -1;            // command packets answered before the device vanishes
  bool user_homes = true;                    // the simulated user does the homing gesture
  int homing_gesture_packets = 1200;         // pull out and push back in, in packets (ms)
  int corrupt_every = 0;                     // every n-th reply gets a bad byte (0: never)
  std::uint8_t buttons = 0;                  // grip buttons held down
  Eigen::Vector3d hand_p_N_m = kFalconWorkspaceCentre_N_m;  // where the hand holds the grip
  double hand_stiffness_N_per_m = 150.0;     // a light hold: forces move the grip visibly
  double hand_damping_Ns_per_m = 4.0;
  double grip_mass_kg = 0.15;
  std::int16_t unhomed_offset_counts = 400;  // encoder zero at power-up, before homing
  bool reversed_motors = false;              // motors wired the other way round: a frame/sign error
};
// clang-format on

class FalconUsbEmulator : public UsbTransport {
 public:
  explicit FalconUsbEmulator(FalconEmulatorOptions options = {});

  int Open(int index) override;
  void Close() override;
  bool IsOpen() const override { return open_; }
  int ControlTransfer(std::uint8_t request_type, std::uint8_t request, std::uint16_t value, std::uint16_t index,
                      std::uint8_t* data, std::uint16_t length, unsigned timeout_ms) override;
  int BulkWrite(const std::uint8_t* data, int length, int* transferred, unsigned timeout_ms) override;
  int BulkRead(std::uint8_t* data, int capacity, int* transferred, unsigned timeout_ms) override;

  // pull the cable now
  void Unplug() { unplugged_ = true; }

  bool firmware_running() const { return firmware_running_; }
  int upload_attempts() const { return upload_attempts_; }
  const std::vector<std::uint8_t>& uploaded_image() const { return image_; }
  long command_packets() const { return command_packets_; }
  const FalconCommand& last_command() const { return last_command_; }
  bool homed() const { return homed_; }
  const Eigen::Vector3d& grip_p_N_m() const { return p_N_m_; }
  // force the motors applied in the last packet, frame N
  const Eigen::Vector3d& motor_force_N_N() const { return f_motor_N_N_; }

 private:
  enum class Boot { kOff, kAwaitHandshake, kAwaitAutobaud, kUploading };

  FalconEmulatorOptions options_;
  bool open_ = false;
  bool unplugged_ = false;
  bool firmware_running_ = false;
  Boot boot_ = Boot::kOff;
  std::uint16_t baud_divisor_ = 0;
  int silent_left_ = 0;
  int upload_attempts_ = 0;
  std::vector<std::uint8_t> image_;
  std::deque<std::uint8_t> out_;            // bytes waiting for the host

  long command_packets_ = 0;
  FalconCommand last_command_;
  Eigen::Vector3d p_N_m_;
  Eigen::Vector3d v_N_m_per_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_motor_N_N_ = Eigen::Vector3d::Zero();
  bool homed_ = false;
  std::uint8_t homed_bits_ = 0;
  long gesture_tick_ = -1;                  // progress of the homing gesture, -1 not started
  double index_theta_rad_ = 0.0;            // arm angle that trips an encoder's index mark

  void AnswerCommand(const FalconCommand& command);
  Eigen::Vector3d HandTarget();
};

}  // namespace hst::dev
