// The Falcon packet decoder (devices/falcon_packet.h): any byte stream, cut into reads of any
// size, with or without FTDI's modem-status bytes, gives events that account for every byte,
// reports that re-encode to exactly the bytes they came from, and no overflow of the decoder's
// fixed buffer. The strict single-frame decoders must agree with the stream decoder.
#include <algorithm>
#include <vector>

#include "devices/falcon_packet.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using hst::fuzz::Check;
using namespace hst::dev;

// a decoded packet carries every byte of its frame but byte 14, which the firmware leaves unused
// (any nibble is accepted; the encoder writes 'A')
bool SameReportBytes(const FalconPacket& encoded, const std::uint8_t* frame) {
  for (std::size_t i = 0; i < kFalconPacketSize; ++i)
    if (i != 14 && encoded[i] != frame[i]) return false;
  return true;
}

// drain every event, checking them against the payload stream they came from
void Drain(FalconStreamDecoder& decoder, const std::vector<std::uint8_t>& stream, std::uint64_t* consumed) {
  FalconStreamEvent event;
  while (decoder.Next(&event)) {
    Check(event.offset == *consumed, "an event does not start where the previous one ended");
    Check(event.bytes > 0 && event.offset + event.bytes <= stream.size(), "an event's bytes lie outside the stream");
    if (event.kind == FalconStreamEvent::Kind::kReport) {
      Check(event.bytes == kFalconPacketSize, "a report is not 16 bytes");
      const FalconPacket encoded = EncodeReport(event.report);
      Check(SameReportBytes(encoded, stream.data() + event.offset), "a decoded report does not re-encode to its bytes");
    } else if (event.kind == FalconStreamEvent::Kind::kBadFrame) {
      Check(!event.check.ok(), "a bad frame without a reason");
      Check(!DescribePacketCheck(event.check).empty(), "a bad frame without a description");
    }
    *consumed += event.bytes;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // byte 0 chooses the read sizes and whether reads are raw USB packets
  const std::size_t chunk = 1 + data[0] % 97;
  const bool usb = (data[0] & 0x80) != 0;
  const std::span<const std::uint8_t> input(data + 1, size - 1);

  // the strict decoders on the first 16 bytes: a report that decodes re-encodes to the same bytes
  FalconReport report;
  const FalconPacketCheck strict = DecodeReport(input, &report);
  if (strict.ok()) {
    const FalconPacket encoded = EncodeReport(report);
    Check(SameReportBytes(encoded, input.data()), "DecodeReport accepted bytes it cannot re-encode");
  }
  Check(!DescribePacketCheck(strict).empty() || strict.ok(), "a rejected packet without a description");
  FalconCommand command;
  if (DecodeCommand(input, &command).ok()) {
    const FalconPacket encoded = EncodeCommand(command);
    Check(SameReportBytes(encoded, input.data()), "DecodeCommand accepted bytes it cannot re-encode");
  }
  const FalconPacketCheck prefix = CheckReportPrefix(input.first(std::min<std::size_t>(input.size(), kFalconPacketSize)));
  Check(prefix.fault != FalconPacketFault::kShort, "CheckReportPrefix said kShort");
  if (input.size() >= kFalconPacketSize) Check(prefix.ok() == strict.ok(), "prefix and strict checks disagree on a whole frame");

  // the stream decoder over reads of `chunk` bytes
  FalconStreamDecoder decoder;
  std::vector<std::uint8_t> payload;  // what the decoder should see after FTDI's status bytes
  std::uint64_t consumed = 0;
  for (std::size_t at = 0; at < input.size(); at += chunk) {
    const std::span<const std::uint8_t> read = input.subspan(at, std::min(chunk, input.size() - at));
    if (usb) {
      for (std::size_t i = 0; i < read.size(); ++i)
        if (i % 64 >= 2) payload.push_back(read[i]);
      decoder.FeedUsbRead(read);
    } else {
      payload.insert(payload.end(), read.begin(), read.end());
      decoder.Feed(read);
    }
    Check(decoder.buffered() <= 1024, "the decoder buffers more than its capacity");
    Drain(decoder, payload, &consumed);
  }
  Check(consumed + decoder.buffered() <= payload.size(), "the decoder invented bytes");
  return 0;
}
