#include "devices/falcon_packet.h"

#include <cstdio>
#include <cstring>

#include "devices/ftdi_setup.h"

namespace hst::dev {
namespace {

constexpr int kStatusByte = 13;
constexpr int kLastByte = 15;

bool IsNibbleByte(std::uint8_t b) { return b >= kFalconNibbleBase && b <= kFalconNibbleBase + 0xf; }

// device byte 13 carries 4 button bits and 3 homing bits: 0x41 + (0..0x7f)
bool IsDeviceStatusByte(std::uint8_t b) { return b >= kFalconNibbleBase && b <= kFalconNibbleBase + 0x7f; }

void PutWord(std::int16_t value, std::uint8_t* out) {
  const auto bits = static_cast<std::uint16_t>(value);
  for (int k = 0; k < 4; ++k) {
    out[k] = static_cast<std::uint8_t>(kFalconNibbleBase + ((bits >> (4 * k)) & 0xf));
  }
}

std::int16_t GetWord(const std::uint8_t* in) {
  std::uint16_t bits = 0;
  for (int k = 0; k < 4; ++k) bits |= static_cast<std::uint16_t>((in[k] - kFalconNibbleBase) & 0xf) << (4 * k);
  return static_cast<std::int16_t>(bits);
}

FalconPacketCheck Fault(FalconPacketFault fault, int index, std::uint8_t value) {
  return FalconPacketCheck{fault, index, value};
}

// checks bytes [0, n) of a frame; device_status selects the device or the host byte-13 range
FalconPacketCheck CheckPrefix(std::span<const std::uint8_t> bytes, bool device_status) {
  const std::size_t n = bytes.size() < kFalconPacketSize ? bytes.size() : kFalconPacketSize;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t b = bytes[i];
    const int idx = static_cast<int>(i);
    if (i == 0) {
      if (b != kFalconFrameStart) return Fault(FalconPacketFault::kBadStart, idx, b);
    } else if (idx == kLastByte) {
      if (b != kFalconFrameEnd) return Fault(FalconPacketFault::kBadEnd, idx, b);
    } else if (idx == kStatusByte) {
      const bool ok = device_status ? IsDeviceStatusByte(b) : IsNibbleByte(b);
      if (!ok) return Fault(FalconPacketFault::kBadStatus, idx, b);
    } else if (!IsNibbleByte(b)) {
      return Fault(FalconPacketFault::kBadNibble, idx, b);
    }
  }
  return {};
}

FalconPacketCheck CheckWhole(std::span<const std::uint8_t> bytes, bool device_status) {
  FalconPacketCheck check = CheckPrefix(bytes, device_status);
  if (check.ok() && bytes.size() < kFalconPacketSize) {
    check = Fault(FalconPacketFault::kShort, static_cast<int>(bytes.size()), 0);
  }
  return check;
}

std::string ByteText(std::uint8_t b) {
  char text[32];
  if (b >= 0x20 && b < 0x7f) {
    std::snprintf(text, sizeof text, "0x%02x ('%c')", b, static_cast<char>(b));
  } else {
    std::snprintf(text, sizeof text, "0x%02x", b);
  }
  return text;
}

}  // namespace

std::string DescribePacketCheck(const FalconPacketCheck& check) {
  const std::string at = "byte " + std::to_string(check.byte_index) + " is " + ByteText(check.value);
  switch (check.fault) {
    case FalconPacketFault::kNone:
      return "valid";
    case FalconPacketFault::kShort:
      return "short packet: " + std::to_string(check.byte_index) + " of 16 bytes";
    case FalconPacketFault::kBadStart:
      return at + ", expected the frame start '<' (0x3c)";
    case FalconPacketFault::kBadNibble:
      if (check.value == kFalconFrameStart) return at + ": a new frame starts inside this one (truncated frame)";
      if (check.value == kFalconFrameEnd) return at + ": the frame ends early (truncated frame)";
      return at + ", expected a nibble 'A'..'P' (0x41..0x50)";
    case FalconPacketFault::kBadStatus:
      return at + ", expected a status byte 0x41..0xc0 (0x41 + buttons | homing << 4)";
    case FalconPacketFault::kBadEnd:
      return at + ", expected the frame end '>' (0x3e)";
  }
  return "unknown fault";
}

FalconPacket EncodeCommand(const FalconCommand& command) {
  FalconPacket p{};
  p[0] = kFalconFrameStart;
  for (int arm = 0; arm < 3; ++arm) PutWord(command.motor[arm], &p[1 + 4 * arm]);
  const std::uint8_t flags = static_cast<std::uint8_t>((command.leds & kFalconLedMask) |
                                                        (command.homing_mode ? kFalconHomingModeBit : 0));
  p[kStatusByte] = static_cast<std::uint8_t>(kFalconNibbleBase + flags);
  p[14] = kFalconNibbleBase;
  p[kLastByte] = kFalconFrameEnd;
  return p;
}

FalconPacketCheck DecodeCommand(std::span<const std::uint8_t> bytes, FalconCommand* command) {
  const FalconPacketCheck check = CheckWhole(bytes, /*device_status=*/false);
  if (!check.ok()) return check;
  for (int arm = 0; arm < 3; ++arm) command->motor[arm] = GetWord(&bytes[1 + 4 * arm]);
  const auto flags = static_cast<std::uint8_t>(bytes[kStatusByte] - kFalconNibbleBase);
  command->leds = flags & kFalconLedMask;
  command->homing_mode = (flags & kFalconHomingModeBit) != 0;
  return check;
}

FalconPacket EncodeReport(const FalconReport& report) {
  FalconPacket p{};
  p[0] = kFalconFrameStart;
  for (int arm = 0; arm < 3; ++arm) PutWord(report.encoders[arm], &p[1 + 4 * arm]);
  const auto status = static_cast<std::uint8_t>((report.buttons & 0xf) | ((report.homing_status & 0x7) << 4));
  p[kStatusByte] = static_cast<std::uint8_t>(kFalconNibbleBase + status);
  p[14] = kFalconNibbleBase;
  p[kLastByte] = kFalconFrameEnd;
  return p;
}

FalconPacketCheck DecodeReport(std::span<const std::uint8_t> bytes, FalconReport* report) {
  const FalconPacketCheck check = CheckWhole(bytes, /*device_status=*/true);
  if (!check.ok()) return check;
  for (int arm = 0; arm < 3; ++arm) report->encoders[arm] = GetWord(&bytes[1 + 4 * arm]);
  const auto status = static_cast<std::uint8_t>(bytes[kStatusByte] - kFalconNibbleBase);
  report->buttons = status & 0xf;
  report->homing_status = (status >> 4) & 0x7;
  return check;
}

FalconPacketCheck CheckReportPrefix(std::span<const std::uint8_t> bytes) {
  return CheckPrefix(bytes, /*device_status=*/true);
}

void FalconStreamDecoder::Feed(std::span<const std::uint8_t> bytes) {
  std::size_t n = bytes.size();
  const std::uint8_t* data = bytes.data();
  if (n == 0) return;  // an empty span may carry a null pointer
  // a read larger than the whole buffer: only its tail can still matter
  if (n > kCapacity) {
    const std::size_t drop = n - kCapacity;
    skipped_bytes_ += buffered() + drop;
    Consume(buffered());
    stream_offset_ += drop;
    data += drop;
    n = kCapacity;
  }
  if (end_ + n > kCapacity) {
    // compact, then drop the oldest bytes if still too full (a caller that never drains)
    const std::size_t have = buffered();
    std::memmove(buffer_.data(), buffer_.data() + begin_, have);
    begin_ = 0;
    end_ = have;
    if (end_ + n > kCapacity) {
      const std::size_t drop = end_ + n - kCapacity;
      skipped_bytes_ += drop;
      Consume(drop);
      std::memmove(buffer_.data(), buffer_.data() + begin_, buffered());
      end_ = buffered();
      begin_ = 0;
    }
  }
  std::memcpy(buffer_.data() + end_, data, n);
  end_ += n;
}

void FalconStreamDecoder::FeedUsbRead(std::span<const std::uint8_t> raw) {
  std::array<std::uint8_t, 512> payload;
  std::size_t offset = 0;
  // process in chunks so that any read size works with a fixed scratch buffer
  while (offset < raw.size()) {
    const std::size_t chunk = raw.size() - offset < payload.size() ? raw.size() - offset : payload.size();
    const std::size_t n = StripFtdiModemStatus(raw.subspan(offset, chunk), payload);
    Feed(std::span<const std::uint8_t>(payload.data(), n));
    offset += chunk;
  }
}

void FalconStreamDecoder::Consume(std::size_t n) {
  begin_ += n;
  stream_offset_ += n;
  if (begin_ == end_) begin_ = end_ = 0;
}

bool FalconStreamDecoder::Next(FalconStreamEvent* event) {
  const std::uint8_t* base = buffer_.data() + begin_;
  const std::size_t have = buffered();
  if (have == 0) return false;

  // garbage before a frame start
  if (base[0] != kFalconFrameStart) {
    std::size_t skip = 1;
    while (skip < have && base[skip] != kFalconFrameStart) ++skip;
    *event = FalconStreamEvent{};
    event->kind = FalconStreamEvent::Kind::kSkipped;
    event->bytes = skip;
    event->offset = stream_offset_;
    event->check = Fault(FalconPacketFault::kBadStart, 0, base[0]);
    skipped_bytes_ += skip;
    Consume(skip);
    return true;
  }

  // a frame start: reject as soon as any byte so far is wrong, otherwise wait for all 16
  const std::size_t window = have < kFalconPacketSize ? have : kFalconPacketSize;
  const FalconPacketCheck check = CheckReportPrefix(std::span<const std::uint8_t>(base, window));
  if (check.ok() && window < kFalconPacketSize) return false;

  *event = FalconStreamEvent{};
  event->offset = stream_offset_;
  if (check.ok()) {
    DecodeReport(std::span<const std::uint8_t>(base, kFalconPacketSize), &event->report);
    event->kind = FalconStreamEvent::Kind::kReport;
    event->bytes = kFalconPacketSize;
    ++reports_;
    Consume(kFalconPacketSize);
    return true;
  }
  // resynchronise: drop up to the next '<' if one comes no later than the offending byte (a
  // truncated frame), otherwise through the offending byte; the skip step above does the rest
  std::size_t drop = static_cast<std::size_t>(check.byte_index) + 1;
  for (std::size_t i = 1; i <= static_cast<std::size_t>(check.byte_index); ++i) {
    if (base[i] == kFalconFrameStart) {
      drop = i;
      break;
    }
  }
  event->kind = FalconStreamEvent::Kind::kBadFrame;
  event->check = check;
  event->bytes = drop;
  ++bad_frames_;
  Consume(drop);
  return true;
}

void FalconStreamDecoder::Reset() {
  begin_ = end_ = 0;
  stream_offset_ = 0;
  reports_ = bad_frames_ = skipped_bytes_ = 0;
}

std::string PacketHex(std::span<const std::uint8_t> bytes) {
  static const char* kDigits = "0123456789abcdef";
  std::string hex;
  hex.reserve(bytes.size() * 2);
  for (std::uint8_t b : bytes) {
    hex.push_back(kDigits[b >> 4]);
    hex.push_back(kDigits[b & 0xf]);
  }
  return hex;
}

}  // namespace hst::dev
