// UsbTransport over libusb-1.0 (Debian's libusb-1.0-0-dev), synchronous transfers.
// Unplugging shows up as LIBUSB_ERROR_NO_DEVICE from the next transfer, which the Falcon
// backend turns into a fault.
#pragma once

#include <string>
#include <vector>

#include "devices/usb_transport.h"

struct libusb_context;
struct libusb_device_handle;

namespace hst::dev {

// one Falcon on the bus
struct UsbFalconLocation {
  int bus = 0;
  int address = 0;
  std::string port_path;  // "1-4.2"
};

class LibusbTransport : public UsbTransport {
 public:
  LibusbTransport();
  ~LibusbTransport() override;
  LibusbTransport(const LibusbTransport&) = delete;
  LibusbTransport& operator=(const LibusbTransport&) = delete;

  // libusb_init's result: non-zero when USB is not usable here (no usbfs, containers)
  int init_status() const { return init_status_; }
  // the Falcons (VID 0x0403, PID 0xCB48) in libusb's enumeration order, which Open(index) uses
  int Enumerate(std::vector<UsbFalconLocation>* falcons);

  int Open(int index) override;
  void Close() override;
  bool IsOpen() const override { return handle_ != nullptr; }
  int ControlTransfer(std::uint8_t request_type, std::uint8_t request, std::uint16_t value, std::uint16_t index,
                      std::uint8_t* data, std::uint16_t length, unsigned timeout_ms) override;
  int BulkWrite(const std::uint8_t* data, int length, int* transferred, unsigned timeout_ms) override;
  int BulkRead(std::uint8_t* data, int capacity, int* transferred, unsigned timeout_ms) override;

 private:
  libusb_context* context_ = nullptr;
  libusb_device_handle* handle_ = nullptr;
  int init_status_ = 0;
};

}  // namespace hst::dev
