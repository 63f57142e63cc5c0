// A UsbTransport that plays a script: every call must be the next expected one (kind, request,
// value, exact bytes written); reads return the scripted bytes (FTDI status bytes included) and
// status. Anything unexpected is recorded in failures() and answered with LIBUSB_ERROR_IO, so a
// test sees both the mismatch and how the code under test handled it.
#pragma once

#include <cstdint>
#include <cstring>
#include <deque>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "devices/ftdi_setup.h"
#include "devices/usb_transport.h"

namespace hst::dev::testing {

class ScriptedUsbTransport : public UsbTransport {
 public:
  enum class Kind { kOpen, kClose, kControl, kWrite, kRead };

  struct Step {
    Kind kind;
    int index = 0;                      // kOpen
    std::uint8_t request = 0;           // kControl
    std::uint16_t value = 0;            // kControl
    bool any_bytes = false;             // kWrite: accept any bytes of this length
    std::vector<std::uint8_t> bytes;    // kWrite: expected; kRead: returned (status bytes included)
    int status = 0;                     // returned status
  };

  ScriptedUsbTransport& ExpectOpen(int index, int status = kUsbOk) {
    return Add({Kind::kOpen, index, 0, 0, false, {}, status});
  }
  ScriptedUsbTransport& ExpectClose() { return Add({Kind::kClose, 0, 0, 0, false, {}, kUsbOk}); }
  ScriptedUsbTransport& ExpectControl(std::uint8_t request, std::uint16_t value, int status = kUsbOk) {
    return Add({Kind::kControl, 0, request, value, false, {}, status});
  }
  ScriptedUsbTransport& ExpectSequence(std::span<const FtdiControlTransfer> seq) {
    for (const auto& t : seq) ExpectControl(t.request, t.value);
    return *this;
  }
  ScriptedUsbTransport& ExpectWrite(std::vector<std::uint8_t> bytes, int status = kUsbOk) {
    return Add({Kind::kWrite, 0, 0, 0, false, std::move(bytes), status});
  }
  ScriptedUsbTransport& ExpectWriteAny(std::size_t length, int status = kUsbOk) {
    return Add({Kind::kWrite, 0, 0, 0, true, std::vector<std::uint8_t>(length), status});
  }
  // payload is wrapped in the 2 FTDI status bytes
  ScriptedUsbTransport& ExpectRead(std::vector<std::uint8_t> payload, int status = kUsbOk) {
    std::vector<std::uint8_t> raw = {0x31, 0x60};
    raw.insert(raw.end(), payload.begin(), payload.end());
    return Add({Kind::kRead, 0, 0, 0, false, std::move(raw), status});
  }
  ScriptedUsbTransport& ExpectReadStatus(int status) {
    return Add({Kind::kRead, 0, 0, 0, false, {}, status});
  }

  // UsbTransport
  int Open(int index) override {
    Step s;
    if (!Take(Kind::kOpen, &s)) return kUsbErrorIo;
    if (s.index != index) Fail("open index " + std::to_string(index) + ", expected " + std::to_string(s.index));
    open_ = s.status == kUsbOk;
    return s.status;
  }
  void Close() override {
    if (!open_) return;  // closing a closed transport is a no-op, as in libusb code
    Step s;
    Take(Kind::kClose, &s);
    open_ = false;
  }
  bool IsOpen() const override { return open_; }
  int ControlTransfer(std::uint8_t request_type, std::uint8_t request, std::uint16_t value, std::uint16_t index,
                      std::uint8_t*, std::uint16_t, unsigned timeout_ms) override {
    Step s;
    if (!Take(Kind::kControl, &s)) return kUsbErrorIo;
    if (request_type != 0x40 || index != 0) Fail("control transfer with request type/index not 0x40/0");
    if (timeout_ms == 0) Fail("control transfer without a timeout");
    if (s.request != request || s.value != value) {
      Fail("control request " + std::to_string(request) + " value " + std::to_string(value) + ", expected request " +
           std::to_string(s.request) + " value " + std::to_string(s.value));
    }
    return s.status;
  }
  int BulkWrite(const std::uint8_t* data, int length, int* transferred, unsigned timeout_ms) override {
    *transferred = 0;
    Step s;
    if (!Take(Kind::kWrite, &s)) return kUsbErrorIo;
    if (timeout_ms == 0) Fail("bulk write without a timeout");
    const bool same_length = static_cast<std::size_t>(length) == s.bytes.size();
    if (!same_length || (!s.any_bytes && !s.bytes.empty() && std::memcmp(data, s.bytes.data(), s.bytes.size()) != 0)) {
      Fail("write of " + std::to_string(length) + " bytes differs from the script (step " + std::to_string(consumed_) + ")");
    }
    written_.emplace_back(data, data + length);
    if (s.status == kUsbOk) *transferred = length;
    return s.status;
  }
  int BulkRead(std::uint8_t* data, int capacity, int* transferred, unsigned timeout_ms) override {
    *transferred = 0;
    Step s;
    if (!Take(Kind::kRead, &s)) return kUsbErrorIo;
    if (timeout_ms == 0) Fail("bulk read without a timeout");
    const int n = std::min(capacity, static_cast<int>(s.bytes.size()));
    if (n > 0) std::memcpy(data, s.bytes.data(), static_cast<std::size_t>(n));
    *transferred = n;
    return s.status;
  }

  const std::vector<std::string>& failures() const { return failures_; }
  std::size_t remaining() const { return script_.size(); }
  const std::vector<std::vector<std::uint8_t>>& written() const { return written_; }

 private:
  std::deque<Step> script_;
  std::vector<std::string> failures_;
  std::vector<std::vector<std::uint8_t>> written_;
  std::size_t consumed_ = 0;
  bool open_ = false;

  ScriptedUsbTransport& Add(Step s) {
    script_.push_back(std::move(s));
    return *this;
  }
  void Fail(const std::string& what) { failures_.push_back(what); }
  static const char* Name(Kind k) {
    switch (k) {
      case Kind::kOpen: return "open";
      case Kind::kClose: return "close";
      case Kind::kControl: return "control";
      case Kind::kWrite: return "write";
      case Kind::kRead: return "read";
    }
    return "?";
  }
  bool Take(Kind kind, Step* out) {
    if (script_.empty()) {
      Fail(std::string("unexpected ") + Name(kind) + " after the end of the script");
      return false;
    }
    if (script_.front().kind != kind) {
      Fail(std::string("got ") + Name(kind) + ", script expects " + Name(script_.front().kind) + " at step " +
           std::to_string(consumed_));
      return false;
    }
    *out = script_.front();
    script_.pop_front();
    ++consumed_;
    return true;
  }
};

}  // namespace hst::dev::testing
