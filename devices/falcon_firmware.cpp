#include "devices/falcon_firmware.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "devices/falcon_packet.h"
#include "devices/ftdi_setup.h"
#include "devices/usb_transport.h"

namespace hst::dev {
namespace {

constexpr std::size_t kMaxFirmwareBytes = 256 * 1024;  // real images are 7-9 KB

std::string Hex(std::span<const std::uint8_t> bytes) {
  std::string s;
  char b[4];
  for (std::uint8_t v : bytes) {
    std::snprintf(b, sizeof b, "%s%02x", s.empty() ? "" : " ", v);
    s += b;
  }
  return s.empty() ? "nothing" : s;
}

bool Lost(int status) { return status == kUsbErrorNoDevice || status == kUsbErrorNotFound; }

// one bulk read with the FTDI status bytes removed
int ReadPayload(UsbTransport& usb, unsigned timeout_ms, std::uint8_t* payload, std::size_t* n) {
  std::uint8_t raw[kFtdiUsbPacketSize];
  int got = 0;
  const int rc = usb.BulkRead(raw, kFtdiUsbPacketSize, &got, timeout_ms);
  const std::size_t len = got > 0 ? static_cast<std::size_t>(got) : 0;
  *n = StripFtdiModemStatus(std::span<const std::uint8_t>(raw, len), std::span<std::uint8_t>(payload, kFtdiUsbPacketSize));
  return rc;
}

int WriteAll(UsbTransport& usb, const std::uint8_t* data, int length, unsigned timeout_ms) {
  int sent = 0;
  const int rc = usb.BulkWrite(data, length, &sent, timeout_ms);
  if (rc < 0) return rc;
  return sent == length ? kUsbOk : kUsbErrorIo;
}

bool HandshakeReplyMatches(const std::uint8_t* p, std::size_t n) {
  const std::uint8_t* want = kBootHandshakeReply.data();
  if (n == kBootHandshakeReply.size()) return std::memcmp(p, want, n) == 0;
  if (n == kBootHandshakeReply.size() - 1) return std::memcmp(p, want + 1, n) == 0;  // Linux: no leading 00
  return false;
}

struct Attempt {
  UsbTransport& usb;
  const FirmwareUploadOptions& options;
  int* usb_status;
  std::string* error;

  bool Fail(int status, const std::string& what) {
    *usb_status = status;
    *error = what;
    if (status < 0) *error += std::string(" (") + UsbStatusName(status) + ")";
    return false;
  }

  bool Handshake() {
    std::uint8_t chunk[kFtdiUsbPacketSize];
    std::string last = "nothing";
    for (int k = 0; k < options.handshake_tries; ++k) {
      int rc = WriteAll(usb, kBootHandshakeSend.data(), static_cast<int>(kBootHandshakeSend.size()), options.timeout_ms);
      if (rc < 0) return Fail(rc, "could not send the boot-loader handshake 0a 43 0d");
      // the reply may arrive split over reads; a silent read ends this try
      std::uint8_t reply[2 * kFtdiUsbPacketSize];
      std::size_t have = 0;
      for (int r = 0; r < 4 && have < kBootHandshakeReply.size(); ++r) {
        std::size_t n = 0;
        rc = ReadPayload(usb, options.timeout_ms, chunk, &n);
        // a timed-out read is one more silent try; any other error ends the attempt
        if (rc < 0 && rc != kUsbErrorTimeout) return Fail(rc, "could not read the boot-loader handshake");
        if (n == 0) break;
        n = std::min(n, sizeof reply - have);
        std::memcpy(reply + have, chunk, n);
        have += n;
        if (HandshakeReplyMatches(reply, have)) return true;
      }
      if (have > 0) last = Hex(std::span<const std::uint8_t>(reply, have));
    }
    return Fail(0, "the boot loader did not answer 0a 43 0d with 00 0a 44 2c 0d after " +
                       std::to_string(options.handshake_tries) + " tries (last reply: " + last + ")");
  }

  bool Autobaud() {
    const std::uint8_t a = kBootAutobaudByte;
    int rc = WriteAll(usb, &a, 1, options.timeout_ms);
    if (rc < 0) return Fail(rc, "could not send the autobaud byte 0x41");
    std::uint8_t reply[kFtdiUsbPacketSize];
    std::size_t n = 0;
    for (int k = 0; k < options.echo_idle_reads; ++k) {
      rc = ReadPayload(usb, options.timeout_ms, reply, &n);
      if (rc < 0 && rc != kUsbErrorTimeout) return Fail(rc, "could not read the autobaud echo");
      if (n == 0) continue;
      if (n == 1 && reply[0] == kBootAutobaudByte) return true;
      return Fail(0, "the boot loader answered the autobaud byte 0x41 with " + Hex(std::span<const std::uint8_t>(reply, n)));
    }
    return Fail(0, "the boot loader did not echo the autobaud byte 0x41");
  }

  bool Blocks(std::span<const std::uint8_t> image, std::size_t* uploaded) {
    const std::size_t block = static_cast<std::size_t>(std::max(1, options.block_size));
    std::uint8_t echo[kFtdiUsbPacketSize];
    for (std::size_t start = 0; start < image.size(); start += block) {
      const std::size_t len = std::min(block, image.size() - start);
      int rc = WriteAll(usb, image.data() + start, static_cast<int>(len), options.timeout_ms);
      if (rc < 0) return Fail(rc, "could not send firmware bytes " + std::to_string(start) + ".." + std::to_string(start + len - 1));
      std::size_t echoed = 0;
      int idle = 0;
      while (echoed < len) {
        std::size_t n = 0;
        rc = ReadPayload(usb, options.timeout_ms, echo, &n);
        if (rc < 0 && rc != kUsbErrorTimeout) return Fail(rc, "could not read the firmware echo at byte " + std::to_string(start + echoed));
        if (n == 0) {
          if (++idle >= options.echo_idle_reads) {
            return Fail(rc, "no echo for firmware byte " + std::to_string(start + echoed) + " of " + std::to_string(image.size()));
          }
          continue;
        }
        idle = 0;
        if (echoed + n > len) {
          return Fail(0, "the boot loader echoed " + std::to_string(echoed + n - len) + " more bytes than sent at byte " +
                             std::to_string(start + len));
        }
        for (std::size_t i = 0; i < n && options.verify_echo; ++i) {
          const std::uint8_t sent = image[start + echoed + i];
          if (echo[i] != sent) {
            char text[96];
            std::snprintf(text, sizeof text, "echo mismatch at firmware byte %zu: sent 0x%02x, got back 0x%02x",
                          start + echoed + i, sent, echo[i]);
            return Fail(0, text);
          }
        }
        echoed += n;
        *uploaded = start + echoed;
      }
    }
    return true;
  }
};

}  // namespace

bool ReadFirmwareFile(const std::string& path, std::vector<std::uint8_t>* image, std::string* error) {
  if (path.empty()) {
    *error = "no firmware file given";
    return false;
  }
  const auto too_large = [&](const std::string& size) {
    *error = "firmware file '" + path + "' is " + size +
             "; Falcon firmware images are 7-9 KB (e.g. nvent_firmware.bin, 8492 bytes): is this the right file?";
    return false;
  };
  // the size before reading, so a wrong path (a disk image, /dev/zero) is never read into memory
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) && static_cast<std::size_t>(info.st_size) > kMaxFirmwareBytes)
    return too_large(std::to_string(info.st_size) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot open firmware file '" + path + "': " + std::strerror(errno);
    return false;
  }
  std::vector<std::uint8_t> bytes(kMaxFirmwareBytes + 1);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (in.bad()) {
    *error = "cannot read firmware file '" + path + "'";
    return false;
  }
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  if (bytes.empty()) {
    *error = "firmware file '" + path + "' is empty";
    return false;
  }
  if (bytes.size() > kMaxFirmwareBytes) return too_large("larger than " + std::to_string(kMaxFirmwareBytes) + " bytes");
  *image = std::move(bytes);
  return true;
}

bool UploadFalconFirmwareOnce(UsbTransport& usb, std::span<const std::uint8_t> image,
                              const FirmwareUploadOptions& options, std::size_t* bytes_uploaded, int* usb_status,
                              std::string* error) {
  *bytes_uploaded = 0;
  *usb_status = 0;
  Attempt attempt{usb, options, usb_status, error};
  std::string setup_error;
  int rc = RunFtdiSequence(usb, FtdiFirmwareModeSequence(), options.timeout_ms, &setup_error);
  if (rc < 0) {
    *usb_status = rc;
    *error = setup_error;
    return false;
  }
  if (!attempt.Handshake()) return false;
  rc = RunFtdiSequence(usb, FtdiBootLoaderBaudSequence(), options.timeout_ms, &setup_error);
  if (rc < 0) {
    *usb_status = rc;
    *error = setup_error;
    return false;
  }
  if (!attempt.Autobaud()) return false;
  if (!attempt.Blocks(image, bytes_uploaded)) return false;
  rc = RunFtdiSequence(usb, FtdiNormalModeSequence(), options.timeout_ms, &setup_error);
  if (rc < 0) {
    *usb_status = rc;
    *error = setup_error;
    return false;
  }
  return true;
}

FirmwareUploadResult UploadFalconFirmware(UsbTransport& usb, int index, std::span<const std::uint8_t> image,
                                          const FirmwareUploadOptions& options, const FirmwareLog& log) {
  FirmwareUploadResult result;
  const auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  for (int attempt = 1; attempt <= std::max(1, options.attempts); ++attempt) {
    result.attempts = attempt;
    std::string error;
    int status = 0;
    if (attempt > 1 || !usb.IsOpen()) {
      usb.Close();
      status = usb.Open(index);
      if (status < 0) {
        result.usb_status = status;
        result.device_lost = Lost(status);
        result.error = std::string("could not reopen the Falcon for firmware attempt ") + std::to_string(attempt) +
                       " (" + UsbStatusName(status) + ")";
        result.attempt_errors.push_back(result.error);
        if (result.device_lost || status == kUsbErrorAccess) return result;
        continue;
      }
    }
    say("firmware attempt " + std::to_string(attempt) + " of " + std::to_string(options.attempts) + ": uploading " +
        std::to_string(image.size()) + " bytes");
    bool ok = UploadFalconFirmwareOnce(usb, image, options, &result.bytes_uploaded, &status, &error);
    if (ok && options.probe_after_upload) {
      const FirmwareProbeResult probe = ProbeFalconFirmware(usb);
      if (!probe.running) {
        ok = false;
        status = probe.usb_status;
        error = "the image was uploaded but the firmware does not answer command packets";
        if (status < 0) error += std::string(" (") + UsbStatusName(status) + ")";
      }
    }
    if (ok) {
      result.ok = true;
      result.error.clear();
      result.usb_status = 0;
      say("firmware loaded on attempt " + std::to_string(attempt));
      return result;
    }
    result.usb_status = status;
    result.error = error;
    result.attempt_errors.push_back("attempt " + std::to_string(attempt) + ": " + error);
    say("firmware attempt " + std::to_string(attempt) + " failed: " + error);
    if (Lost(status)) {
      result.device_lost = true;
      result.error = "the Falcon disappeared during the firmware upload: " + error;
      return result;
    }
  }
  result.error = "firmware upload failed after " + std::to_string(result.attempts) + " attempts; last: " + result.error;
  return result;
}

FirmwareProbeResult ProbeFalconFirmware(UsbTransport& usb, int exchanges, unsigned timeout_ms) {
  FirmwareProbeResult probe;
  FalconCommand idle;
  idle.homing_mode = true;
  const FalconPacket packet = EncodeCommand(idle);
  FalconStreamDecoder decoder;
  std::uint8_t raw[kFtdiUsbPacketSize];
  for (int k = 0; k < exchanges; ++k) {
    ++probe.exchanges;
    int sent = 0;
    int rc = usb.BulkWrite(packet.data(), static_cast<int>(packet.size()), &sent, timeout_ms);
    if (rc < 0) {
      probe.usb_status = rc;
      return probe;
    }
    // the reply may take a few FTDI latency periods; status-only reads are normal
    for (int r = 0; r < 4; ++r) {
      int got = 0;
      rc = usb.BulkRead(raw, kFtdiUsbPacketSize, &got, timeout_ms);
      if (rc < 0 && rc != kUsbErrorTimeout) {
        probe.usb_status = rc;
        return probe;
      }
      decoder.FeedUsbRead(std::span<const std::uint8_t>(raw, got > 0 ? static_cast<std::size_t>(got) : 0));
      FalconStreamEvent event;
      while (decoder.Next(&event)) {
        if (event.kind == FalconStreamEvent::Kind::kReport) {
          probe.running = true;
          return probe;
        }
      }
      if (rc == kUsbErrorTimeout) break;
    }
  }
  return probe;
}

}  // namespace hst::dev
