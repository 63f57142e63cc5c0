// The FTDI USB-serial set-up of the Falcon, as data: the vendor control transfers that put the
// chip into firmware-upload mode and into normal (1 kHz packet) mode.
//
// Facts from libnifalcon's FalconComm.h / FalconCommLibUSB.cpp, re-expressed as tables:
//   firmware mode: purge RX and TX, latency timer 16 ms, 9600 baud, 8N1, no flow control,
//                  RTS low, DTR low, DTR high  ... handshake 1 ...  DTR low, baud divisor 0x15
//   normal mode:   latency timer 1 ms, baud divisor 0x2, purge RX and TX
// FT232 baud divisors: 0x4138 = 9600 baud, 0x15 = 3 MHz / 21 (~142.9 kbaud, the DSP boot
// loader), 0x2 = 3 MHz / 2 (1.5 Mbaud). Every transfer gets a finite timeout (libnifalcon has
// one with timeout 0, i.e. forever).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace hst::dev {

class UsbTransport;

// clang-format off
inline constexpr std::uint8_t kFtdiRequestTypeOut = 0x40;  // vendor, host to device, device recipient
inline constexpr std::uint8_t kFtdiReset          = 0;     // value 0 reset, 1 purge RX, 2 purge TX
inline constexpr std::uint8_t kFtdiModemCtrl      = 1;     // value = mask << 8 | level
inline constexpr std::uint8_t kFtdiSetFlowCtrl    = 2;
inline constexpr std::uint8_t kFtdiSetBaudRate    = 3;     // value = divisor
inline constexpr std::uint8_t kFtdiSetData        = 4;     // value = bits | parity << 8 | stop << 11
inline constexpr std::uint8_t kFtdiSetLatencyTimer = 9;    // value = milliseconds

struct FtdiControlTransfer {
  std::uint8_t request_type;                 // always kFtdiRequestTypeOut here
  std::uint8_t request;                      // kFtdi* request
  std::uint16_t value;
  std::uint16_t index;                       // 0: the only interface
  const char* what;                          // for error messages: "set latency timer 16 ms"
};
// clang-format on

// purge both buffers; run right after opening
std::span<const FtdiControlTransfer> FtdiOpenSequence();
// line set-up before the boot-loader handshake (ends with DTR high, which resets the DSP)
std::span<const FtdiControlTransfer> FtdiFirmwareModeSequence();
// after the first handshake: DTR low, boot-loader baud rate
std::span<const FtdiControlTransfer> FtdiBootLoaderBaudSequence();
// after the firmware upload, and on every open of a Falcon whose firmware runs
std::span<const FtdiControlTransfer> FtdiNormalModeSequence();

// runs the transfers in order; on the first failure returns its status and fills *error with
// "FTDI set-up failed at '<what>': LIBUSB_ERROR_..."
int RunFtdiSequence(UsbTransport& usb, std::span<const FtdiControlTransfer> sequence, unsigned timeout_ms,
                    std::string* error);

// removes the 2 modem-status bytes that start every 64-byte packet of a bulk-IN read; returns
// the payload length written to out (out may be smaller than in: the rest is dropped)
std::size_t StripFtdiModemStatus(std::span<const std::uint8_t> in, std::span<std::uint8_t> out);

}  // namespace hst::dev
