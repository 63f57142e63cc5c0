// Loading the Falcon's firmware: its DSP (TMS320) boots from a serial boot loader behind the
// FTDI chip, and the firmware (Novint's, never shipped with this project: the user supplies the
// file) has to be uploaded at every power-up.
//
// One attempt (facts from libnifalcon's FalconComm.h / FalconCommLibUSB.cpp / FalconFirmware.cpp):
//   1. FTDI firmware-mode set-up (devices/ftdi_setup.h), ending with DTR high
//   2. send 0a 43 0d, expect 00 0a 44 2c 0d (Linux drops the leading 00); repeat until it answers
//   3. DTR low, boot-loader baud rate
//   4. send the autobaud byte 'A' (0x41), expect it echoed. libnifalcon's documentation says
//      "send 0x40, receive 0x41" but all three of its back-ends send 0x41 and expect 0x41, which
//      is how the TMS320C28x SCI boot loader locks its baud rate (it echoes the 'A'); we follow
//      the code.
//   5. send the image in 62-byte blocks (one 64-byte USB packet minus the 2 FTDI status bytes),
//      reading back the echo of each block and comparing it byte by byte
//   6. FTDI normal-mode set-up, then check that the firmware answers command packets
// Failed attempts close and reopen the device (a user-visible libnifalcon lesson: the first
// load often fails and works after retries). A vanished device (NO_DEVICE, NOT_FOUND on reopen)
// stops at once: retrying cannot help.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace hst::dev {

class UsbTransport;

inline constexpr std::array<std::uint8_t, 3> kBootHandshakeSend = {0x0a, 0x43, 0x0d};
inline constexpr std::array<std::uint8_t, 5> kBootHandshakeReply = {0x00, 0x0a, 0x44, 0x2c, 0x0d};
inline constexpr std::uint8_t kBootAutobaudByte = 0x41;

// clang-format off
struct FirmwareUploadOptions {
  int attempts = 10;                         // whole attempts, close/reopen between them
  int handshake_tries = 100;                 // 0a 43 0d exchanges per attempt
  unsigned timeout_ms = 1000;                // every USB transfer
  int block_size = 62;                       // bytes per block (62 + 2 status = one USB packet)
  int echo_idle_reads = 50;                  // reads without an echo byte before a block counts as lost
  bool verify_echo = true;                   // compare the echo byte by byte
  bool probe_after_upload = true;            // the attempt succeeds only if the firmware then answers
};

struct FirmwareUploadResult {
  bool ok = false;
  int attempts = 0;                          // attempts made
  std::size_t bytes_uploaded = 0;            // echoed bytes in the last attempt
  int usb_status = 0;                        // last USB error (0: none)
  bool device_lost = false;                  // unplugged during the upload
  std::string error;                         // why it failed, for the user
  std::vector<std::string> attempt_errors;   // one line per failed attempt
};

struct FirmwareProbeResult {
  bool running = false;                      // a valid report came back
  int usb_status = 0;                        // the USB error that stopped the probe (0: none)
  int exchanges = 0;                         // command packets sent
};
// clang-format on

using FirmwareLog = std::function<void(const std::string&)>;

// reads a firmware image; errors name the file
bool ReadFirmwareFile(const std::string& path, std::vector<std::uint8_t>* image, std::string* error);

// one upload attempt on an open transport (steps 1..6 above without the probe)
bool UploadFalconFirmwareOnce(UsbTransport& usb, std::span<const std::uint8_t> image,
                              const FirmwareUploadOptions& options, std::size_t* bytes_uploaded, int* usb_status,
                              std::string* error);

// the whole procedure with retries; usb must be open on device `index` (reopened on retries)
FirmwareUploadResult UploadFalconFirmware(UsbTransport& usb, int index, std::span<const std::uint8_t> image,
                                          const FirmwareUploadOptions& options = {}, const FirmwareLog& log = {});

// does firmware run? Sends zero-force command packets (normal mode must be set up) and waits
// for a valid report; the Falcon without firmware stays silent
FirmwareProbeResult ProbeFalconFirmware(UsbTransport& usb, int exchanges = 20, unsigned timeout_ms = 100);

}  // namespace hst::dev
