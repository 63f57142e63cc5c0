#include "devices/ftdi_setup.h"

#include <array>

#include "devices/usb_transport.h"

namespace hst::dev {
namespace {

// clang-format off
constexpr std::uint16_t kPurgeRx   = 1;
constexpr std::uint16_t kPurgeTx   = 2;
constexpr std::uint16_t kDtrHigh   = 0x0101;  // mask 0x1, level 1
constexpr std::uint16_t kDtrLow    = 0x0100;
constexpr std::uint16_t kRtsLow    = 0x0200;  // mask 0x2, level 0
constexpr std::uint16_t kBaud9600  = 0x4138;
constexpr std::uint16_t kBaudBoot  = 0x15;
constexpr std::uint16_t kBaudNormal = 0x2;
constexpr std::uint16_t kData8N1   = 8;       // 8 data bits, no parity, 1 stop bit

constexpr std::array kOpen = {
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiReset, kPurgeRx, 0, "purge RX buffer"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiReset, kPurgeTx, 0, "purge TX buffer"},
};

constexpr std::array kFirmwareMode = {
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiReset,           kPurgeRx,  0, "purge RX buffer"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiReset,           kPurgeTx,  0, "purge TX buffer"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiSetLatencyTimer, 16,        0, "set latency timer 16 ms"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiSetBaudRate,     kBaud9600, 0, "set 9600 baud"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiSetData,         kData8N1,  0, "set 8N1"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiSetFlowCtrl,     0,         0, "disable flow control"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiModemCtrl,       kRtsLow,   0, "set RTS low"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiModemCtrl,       kDtrLow,   0, "set DTR low"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiModemCtrl,       kDtrHigh,  0, "set DTR high"},
};

constexpr std::array kBootLoaderBaud = {
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiModemCtrl,   kDtrLow,   0, "set DTR low"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiSetBaudRate, kBaudBoot, 0, "set boot-loader baud (divisor 0x15)"},
};

constexpr std::array kNormalMode = {
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiSetLatencyTimer, 1,           0, "set latency timer 1 ms"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiSetBaudRate,     kBaudNormal, 0, "set normal baud (divisor 0x2)"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiReset,           kPurgeRx,    0, "purge RX buffer"},
  FtdiControlTransfer{kFtdiRequestTypeOut, kFtdiReset,           kPurgeTx,    0, "purge TX buffer"},
};
// clang-format on

}  // namespace

std::span<const FtdiControlTransfer> FtdiOpenSequence() { return kOpen; }
std::span<const FtdiControlTransfer> FtdiFirmwareModeSequence() { return kFirmwareMode; }
std::span<const FtdiControlTransfer> FtdiBootLoaderBaudSequence() { return kBootLoaderBaud; }
std::span<const FtdiControlTransfer> FtdiNormalModeSequence() { return kNormalMode; }

int RunFtdiSequence(UsbTransport& usb, std::span<const FtdiControlTransfer> sequence, unsigned timeout_ms,
                    std::string* error) {
  for (const FtdiControlTransfer& t : sequence) {
    const int rc = usb.ControlTransfer(t.request_type, t.request, t.value, t.index, nullptr, 0, timeout_ms);
    if (rc < 0) {
      if (error) *error = std::string("FTDI set-up failed at '") + t.what + "': " + UsbStatusName(rc);
      return rc;
    }
  }
  return kUsbOk;
}

std::size_t StripFtdiModemStatus(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) {
  std::size_t written = 0;
  for (std::size_t packet = 0; packet < in.size(); packet += kFtdiUsbPacketSize) {
    const std::size_t end = packet + kFtdiUsbPacketSize < in.size() ? packet + kFtdiUsbPacketSize : in.size();
    for (std::size_t i = packet + 2; i < end && written < out.size(); ++i) out[written++] = in[i];
  }
  return written;
}

}  // namespace hst::dev
