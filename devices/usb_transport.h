// The thin USB layer under the Falcon backend: open the n-th Falcon, control transfers, bulk
// transfers with timeouts. The libusb-1.0 implementation is LibusbTransport; tests use a
// scripted fake, `falcon bringup --simulate` uses FalconUsbEmulator.
//
// Every call returns a libusb-style status: 0 on success, a negative UsbStatus on failure, so
// that the real transport passes libusb's codes through unchanged.
#pragma once

#include <cstdint>

namespace hst::dev {

// clang-format off
inline constexpr std::uint16_t kFalconVendorId  = 0x0403;  // FTDI
inline constexpr std::uint16_t kFalconProductId = 0xcb48;  // Novint Falcon
inline constexpr std::uint8_t  kFalconEndpointOut = 0x02;  // bulk OUT
inline constexpr std::uint8_t  kFalconEndpointIn  = 0x81;  // bulk IN
inline constexpr int           kFtdiUsbPacketSize = 64;    // full-speed bulk packet; 2 status bytes each

// the libusb-1.0 error codes (same values, so libusb results need no translation)
enum UsbStatus : int {
  kUsbOk               = 0,
  kUsbErrorIo          = -1,
  kUsbErrorInvalidParam = -2,
  kUsbErrorAccess      = -3,                                // permissions: the udev rule is missing
  kUsbErrorNoDevice    = -4,                                // unplugged
  kUsbErrorNotFound    = -5,
  kUsbErrorBusy        = -6,                                // claimed by another program or driver
  kUsbErrorTimeout     = -7,
  kUsbErrorOverflow    = -8,
  kUsbErrorPipe        = -9,
  kUsbErrorInterrupted = -10,
  kUsbErrorNoMem       = -11,
  kUsbErrorNotSupported = -12,
  kUsbErrorOther       = -99,
};
// clang-format on

// "LIBUSB_ERROR_NO_DEVICE" etc.; a static string
const char* UsbStatusName(int status);

class UsbTransport {
 public:
  virtual ~UsbTransport() = default;

  // open the index-th device with VID 0x0403 / PID 0xCB48 and claim interface 0
  virtual int Open(int index) = 0;
  // release and close; safe to call when not open
  virtual void Close() = 0;
  virtual bool IsOpen() const = 0;

  // vendor control transfer (the FTDI set-up requests); returns bytes transferred or an error
  virtual int ControlTransfer(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                              std::uint16_t index, std::uint8_t* data, std::uint16_t length,
                              unsigned timeout_ms) = 0;
  // bulk OUT on endpoint 0x02; *transferred is set also on timeout
  virtual int BulkWrite(const std::uint8_t* data, int length, int* transferred, unsigned timeout_ms) = 0;
  // bulk IN on endpoint 0x81; the data start with the FTDI modem-status bytes (2 per 64 bytes)
  virtual int BulkRead(std::uint8_t* data, int capacity, int* transferred, unsigned timeout_ms) = 0;
};

}  // namespace hst::dev
