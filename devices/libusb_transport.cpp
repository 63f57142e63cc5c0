#include "devices/libusb_transport.h"

#include <libusb.h>

namespace hst::dev {
namespace {

bool IsFalcon(libusb_device* device) {
  libusb_device_descriptor desc;
  if (libusb_get_device_descriptor(device, &desc) != LIBUSB_SUCCESS) return false;
  return desc.idVendor == kFalconVendorId && desc.idProduct == kFalconProductId;
}

std::string PortPath(libusb_device* device) {
  std::uint8_t ports[8];
  const int n = libusb_get_port_numbers(device, ports, 8);
  std::string path = std::to_string(libusb_get_bus_number(device));
  for (int i = 0; i < n; ++i) path += (i == 0 ? "-" : ".") + std::to_string(ports[i]);
  return path;
}

}  // namespace

LibusbTransport::LibusbTransport() {
  init_status_ = libusb_init(&context_);
  if (init_status_ != LIBUSB_SUCCESS) context_ = nullptr;
}

LibusbTransport::~LibusbTransport() {
  Close();
  if (context_) libusb_exit(context_);
}

int LibusbTransport::Enumerate(std::vector<UsbFalconLocation>* falcons) {
  falcons->clear();
  if (!context_) return init_status_ != 0 ? init_status_ : kUsbErrorOther;
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(context_, &list);
  if (n < 0) return static_cast<int>(n);
  for (ssize_t i = 0; i < n; ++i) {
    if (!IsFalcon(list[i])) continue;
    falcons->push_back({libusb_get_bus_number(list[i]), libusb_get_device_address(list[i]), PortPath(list[i])});
  }
  libusb_free_device_list(list, 1);
  return kUsbOk;
}

int LibusbTransport::Open(int index) {
  Close();
  if (!context_) return init_status_ != 0 ? init_status_ : kUsbErrorOther;
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(context_, &list);
  if (n < 0) return static_cast<int>(n);
  libusb_device* found = nullptr;
  int seen = 0;
  for (ssize_t i = 0; i < n && !found; ++i) {
    if (IsFalcon(list[i]) && seen++ == index) found = list[i];
  }
  int rc = found ? libusb_open(found, &handle_) : LIBUSB_ERROR_NOT_FOUND;
  libusb_free_device_list(list, 1);
  if (rc != LIBUSB_SUCCESS) {
    handle_ = nullptr;
    return rc;
  }
  // if a kernel driver (ftdi_sio) has bound the interface, let libusb detach and reattach it
  libusb_set_auto_detach_kernel_driver(handle_, 1);
  rc = libusb_claim_interface(handle_, 0);
  if (rc != LIBUSB_SUCCESS) {
    libusb_close(handle_);
    handle_ = nullptr;
    return rc;
  }
  return kUsbOk;
}

void LibusbTransport::Close() {
  if (!handle_) return;
  libusb_release_interface(handle_, 0);
  libusb_close(handle_);
  handle_ = nullptr;
}

int LibusbTransport::ControlTransfer(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                                     std::uint16_t index, std::uint8_t* data, std::uint16_t length,
                                     unsigned timeout_ms) {
  if (!handle_) return kUsbErrorNoDevice;
  return libusb_control_transfer(handle_, request_type, request, value, index, data, length, timeout_ms);
}

int LibusbTransport::BulkWrite(const std::uint8_t* data, int length, int* transferred, unsigned timeout_ms) {
  *transferred = 0;
  if (!handle_) return kUsbErrorNoDevice;
  // libusb takes a non-const buffer for both directions; an OUT transfer does not write to it
  return libusb_bulk_transfer(handle_, kFalconEndpointOut, const_cast<std::uint8_t*>(data), length, transferred,
                              timeout_ms);
}

int LibusbTransport::BulkRead(std::uint8_t* data, int capacity, int* transferred, unsigned timeout_ms) {
  *transferred = 0;
  if (!handle_) return kUsbErrorNoDevice;
  return libusb_bulk_transfer(handle_, kFalconEndpointIn, data, capacity, transferred, timeout_ms);
}

}  // namespace hst::dev
