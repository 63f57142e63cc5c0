// The Novint Falcon's 16-byte packets (Novint SDK firmware) and a stream decoder for them.
//
// Wire format (facts from libnifalcon's FalconFirmwareNovintSDK, re-derived, not copied):
//   byte 0       '<' (0x3c)
//   bytes 1..12  three signed 16-bit values, 4 nibbles each, least-significant nibble first;
//                every nibble is sent as 0x41 + nibble ('A'..'P')
//                  host -> device: motor commands;  device -> host: encoder counts
//   byte 13      host -> device: 0x41 + (LED bits | homing-mode bit)          ('A'..'P')
//                device -> host: 0x41 + (buttons | homing status << 4)        (0x41..0xc0)
//   byte 14      0x41 + nibble (unused by the firmware, the host sends 'A')
//   byte 15      '>' (0x3e)
// No valid payload byte is '<' or '>', so after a bad frame the next '<' is the only place a
// frame can start: that is how the stream decoder resynchronises.
//
// Bit values follow libnifalcon's code (its header comment disagrees): LEDs green 0x2, blue 0x4,
// red 0x8, homing mode 0x1; homing status bit i = encoder i homed. Verify on hardware.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace hst::dev {

inline constexpr std::size_t kFalconPacketSize = 16;
using FalconPacket = std::array<std::uint8_t, kFalconPacketSize>;

// clang-format off
inline constexpr std::uint8_t kFalconFrameStart   = 0x3c;  // '<'
inline constexpr std::uint8_t kFalconFrameEnd     = 0x3e;  // '>'
inline constexpr std::uint8_t kFalconNibbleBase   = 0x41;  // 'A' encodes nibble 0

inline constexpr std::uint8_t kFalconLedGreen     = 0x2;   // host byte 13 bits
inline constexpr std::uint8_t kFalconLedBlue      = 0x4;
inline constexpr std::uint8_t kFalconLedRed       = 0x8;
inline constexpr std::uint8_t kFalconLedMask      = 0xe;
inline constexpr std::uint8_t kFalconHomingModeBit = 0x1;

inline constexpr std::uint8_t kFalconButtonPlus    = 0x1;  // 4-button grip (device byte 13, low nibble)
inline constexpr std::uint8_t kFalconButtonForward = 0x2;
inline constexpr std::uint8_t kFalconButtonCenter  = 0x4;
inline constexpr std::uint8_t kFalconButtonMinus   = 0x8;
inline constexpr std::uint8_t kFalconAllHomed      = 0x7;  // homing status: all three encoders homed

// what the host sends every I/O loop
struct FalconCommand {
  std::array<std::int16_t, 3> motor{};       // motor commands, libnifalcon units (-torque N·m * 10000)
  std::uint8_t leds = 0;                     // kFalconLed* bits
  bool homing_mode = false;                  // must be set in every packet while homing is wanted
};

// what the Falcon answers
struct FalconReport {
  std::array<std::int16_t, 3> encoders{};    // encoder counts per arm (signed, quadrature x4)
  std::uint8_t buttons = 0;                  // kFalconButton* bits
  std::uint8_t homing_status = 0;            // bit i = encoder i homed (3 bits)
  bool AllHomed() const { return (homing_status & kFalconAllHomed) == kFalconAllHomed; }
};
// clang-format on

// why a frame was rejected: the first offending byte
enum class FalconPacketFault : std::uint8_t {
  kNone,
  kShort,      // fewer than 16 bytes
  kBadStart,   // byte 0 is not '<'
  kBadNibble,  // a nibble byte outside 'A'..'P'
  kBadStatus,  // byte 13 outside its range
  kBadEnd,     // byte 15 is not '>'
};

struct FalconPacketCheck {
  FalconPacketFault fault = FalconPacketFault::kNone;
  int byte_index = -1;      // offending byte, -1 when none
  std::uint8_t value = 0;   // its value
  bool ok() const { return fault == FalconPacketFault::kNone; }
};

// a sentence for people, e.g. "byte 5 is 0x3c ('<'), expected a nibble 'A'..'P' (0x41..0x50)"
std::string DescribePacketCheck(const FalconPacketCheck& check);

// the packet the host sends
FalconPacket EncodeCommand(const FalconCommand& command);
// strict decoding of a host packet (tests, diagnostics)
FalconPacketCheck DecodeCommand(std::span<const std::uint8_t> bytes, FalconCommand* command);

// the packet the Falcon sends (used by the emulator and by tests)
FalconPacket EncodeReport(const FalconReport& report);
// strict decoding of a device packet: every byte is checked, not only the frame bytes
FalconPacketCheck DecodeReport(std::span<const std::uint8_t> bytes, FalconReport* report);
// checks the first bytes.size() bytes of a device packet (a frame still arriving); kShort is
// never returned, so a prefix that can still become a valid frame gives ok()
FalconPacketCheck CheckReportPrefix(std::span<const std::uint8_t> bytes);

// one thing the stream decoder found
struct FalconStreamEvent {
  enum class Kind : std::uint8_t {
    kReport,    // a valid frame; report is filled
    kBadFrame,  // a frame start whose frame was invalid; check says why
    kSkipped,   // bytes before the next frame start were dropped
  };
  Kind kind = Kind::kReport;
  FalconReport report;
  FalconPacketCheck check;
  std::size_t bytes = 0;         // bytes this event consumed
  std::uint64_t offset = 0;      // position of its first byte in the whole stream
};

// reassembles device packets from arbitrary reads: partial frames, several frames per read,
// garbage between frames. Fixed buffer, no allocation: safe in the 1 kHz loop.
class FalconStreamDecoder {
 public:
  // payload bytes (FTDI modem-status bytes already removed)
  void Feed(std::span<const std::uint8_t> bytes);
  // one raw bulk-IN read: strips the 2 modem-status bytes of every 64-byte USB packet, then Feed
  void FeedUsbRead(std::span<const std::uint8_t> raw);
  // the next event; false when more bytes are needed
  bool Next(FalconStreamEvent* event);
  void Reset();

  std::uint64_t reports() const { return reports_; }
  std::uint64_t bad_frames() const { return bad_frames_; }
  std::uint64_t skipped_bytes() const { return skipped_bytes_; }
  std::size_t buffered() const { return end_ - begin_; }

 private:
  static constexpr std::size_t kCapacity = 1024;
  std::array<std::uint8_t, kCapacity> buffer_{};
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  std::uint64_t stream_offset_ = 0;  // stream position of buffer_[begin_]
  std::uint64_t reports_ = 0;
  std::uint64_t bad_frames_ = 0;
  std::uint64_t skipped_bytes_ = 0;

  void Consume(std::size_t n);
};

// "3c41414141..." for diagnostics
std::string PacketHex(std::span<const std::uint8_t> bytes);

}  // namespace hst::dev
