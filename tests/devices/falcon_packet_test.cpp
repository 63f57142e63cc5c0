// The 16-byte Falcon packet codec and the stream decoder: every field round-trips, every byte
// is validated, partial reads, 64-byte USB reads with modem-status bytes, resynchronisation.
#include "devices/falcon_packet.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "devices/ftdi_setup.h"

namespace hst::dev {
namespace {

std::vector<std::uint8_t> Bytes(const std::string& s) { return {s.begin(), s.end()}; }

std::vector<FalconStreamEvent> Drain(FalconStreamDecoder& d) {
  std::vector<FalconStreamEvent> events;
  FalconStreamEvent e;
  while (d.Next(&e)) events.push_back(e);
  return events;
}

TEST(FalconPacket, NullCommandIsTheDocumentedIdleString) {
  const FalconPacket p = EncodeCommand(FalconCommand{});
  EXPECT_EQ(std::string(p.begin(), p.end()), "<AAAAAAAAAAAAAA>");
}

TEST(FalconPacket, DocumentedEncoderExampleDecodesWithItsSign) {
  // libnifalcon's header works an example: nibbles J, F, K, P (9, 5, 10, 15, least significant
  // first) make 0xFA59, which it calls 1447; as a signed 16-bit value it is -1447 (the docs'
  // sign slip; libnifalcon's code, and ours, give -1447)
  FalconReport r;
  const auto bytes = Bytes("<JFKPAAAAAAAAAA>");
  ASSERT_TRUE(DecodeReport(bytes, &r).ok());
  EXPECT_EQ(r.encoders[0], static_cast<std::int16_t>(0xFA59));
  EXPECT_EQ(r.encoders[0], -1447);
}

TEST(FalconPacket, CommandFieldsRoundTrip) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> word(-32768, 32767);
  for (int trial = 0; trial < 2000; ++trial) {
    FalconCommand c;
    for (auto& m : c.motor) m = static_cast<std::int16_t>(word(rng));
    c.leds = static_cast<std::uint8_t>((trial % 8) << 1);
    c.homing_mode = trial % 3 == 0;
    const FalconPacket p = EncodeCommand(c);
    FalconCommand back;
    ASSERT_TRUE(DecodeCommand(p, &back).ok()) << PacketHex(p);
    EXPECT_EQ(back.motor, c.motor);
    EXPECT_EQ(back.leds, c.leds);
    EXPECT_EQ(back.homing_mode, c.homing_mode);
    for (std::size_t i = 1; i < 15; ++i) {
      EXPECT_GE(p[i], 0x41);
      EXPECT_LE(p[i], 0x50);
    }
  }
}

TEST(FalconPacket, ExtremeWordsAndBitsLandWhereExpected) {
  FalconCommand c;
  c.motor = {-32768, 32767, -1};
  c.leds = kFalconLedRed | kFalconLedGreen;
  c.homing_mode = true;
  const FalconPacket p = EncodeCommand(c);
  // -32768 = 0x8000: nibbles 0,0,0,8 least significant first
  EXPECT_EQ(std::string(p.begin() + 1, p.begin() + 5), "AAAI");
  EXPECT_EQ(std::string(p.begin() + 5, p.begin() + 9), "PPPH");
  EXPECT_EQ(std::string(p.begin() + 9, p.begin() + 13), "PPPP");
  EXPECT_EQ(p[13], 0x41 + (0x8 | 0x2 | 0x1));
}

TEST(FalconPacket, ReportFieldsRoundTrip) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> word(-32768, 32767);
  for (int trial = 0; trial < 2000; ++trial) {
    FalconReport r;
    for (auto& e : r.encoders) e = static_cast<std::int16_t>(word(rng));
    r.buttons = static_cast<std::uint8_t>(trial & 0xf);
    r.homing_status = static_cast<std::uint8_t>((trial >> 4) & 0x7);
    const FalconPacket p = EncodeReport(r);
    FalconReport back;
    ASSERT_TRUE(DecodeReport(p, &back).ok()) << PacketHex(p);
    EXPECT_EQ(back.encoders, r.encoders);
    EXPECT_EQ(back.buttons, r.buttons);
    EXPECT_EQ(back.homing_status, r.homing_status);
    EXPECT_EQ(back.AllHomed(), r.homing_status == 7);
  }
}

TEST(FalconPacket, EveryButtonMaskDecodes) {
  for (std::uint8_t mask : {kFalconButtonPlus, kFalconButtonForward, kFalconButtonCenter, kFalconButtonMinus}) {
    FalconReport r;
    r.buttons = mask;
    FalconReport back;
    ASSERT_TRUE(DecodeReport(EncodeReport(r), &back).ok());
    EXPECT_EQ(back.buttons, mask);
    EXPECT_EQ(back.homing_status, 0);
  }
}

TEST(FalconPacket, EveryByteIsValidated) {
  const FalconPacket good = EncodeReport(FalconReport{{1, -2, 3}, 5, 7});
  // each position with a value that is invalid there is rejected at that position
  for (int i = 0; i < 16; ++i) {
    for (int v = 0; v < 256; ++v) {
      FalconPacket bad = good;
      bad[i] = static_cast<std::uint8_t>(v);
      bool valid_here;
      if (i == 0) valid_here = v == '<';
      else if (i == 15) valid_here = v == '>';
      else if (i == 13) valid_here = v >= 0x41 && v <= 0xc0;
      else valid_here = v >= 0x41 && v <= 0x50;
      FalconReport r;
      const FalconPacketCheck check = DecodeReport(bad, &r);
      EXPECT_EQ(check.ok(), valid_here) << "byte " << i << " value " << v;
      if (!valid_here) {
        EXPECT_EQ(check.byte_index, i);
        EXPECT_EQ(check.value, v);
      }
    }
  }
}

TEST(FalconPacket, AtSignStatusIsRejectedNotAllHomed) {
  // libnifalcon reads '@' (0x40) in byte 13 as 0xff - 0x41 ... = all homed; we reject it
  auto bytes = Bytes("<AAAAAAAAAAAA@A>");
  FalconReport r;
  const FalconPacketCheck check = DecodeReport(bytes, &r);
  EXPECT_EQ(check.fault, FalconPacketFault::kBadStatus);
  EXPECT_EQ(check.byte_index, 13);
  EXPECT_NE(DescribePacketCheck(check).find("byte 13"), std::string::npos);
}

TEST(FalconPacket, ShortAndMisframedPacketsSayWhy) {
  FalconReport r;
  auto shortp = Bytes("<AAAAAA");
  EXPECT_EQ(DecodeReport(shortp, &r).fault, FalconPacketFault::kShort);
  auto nostart = Bytes("AAAAAAAAAAAAAAA>");
  EXPECT_EQ(DecodeReport(nostart, &r).fault, FalconPacketFault::kBadStart);
  auto noend = Bytes("<AAAAAAAAAAAAAAA");
  EXPECT_EQ(DecodeReport(noend, &r).fault, FalconPacketFault::kBadEnd);
  auto truncated = Bytes("<AAAA<AAAAAAAAAA");
  const FalconPacketCheck c = DecodeReport(truncated, &r);
  EXPECT_EQ(c.byte_index, 5);
  EXPECT_NE(DescribePacketCheck(c).find("truncated"), std::string::npos);
  // host packets: byte 13 is a nibble only
  FalconCommand cmd;
  auto hostbad = Bytes("<AAAAAAAAAAAAQA>");
  EXPECT_EQ(DecodeCommand(hostbad, &cmd).fault, FalconPacketFault::kBadStatus);
}

TEST(FalconStreamDecoder, ReassemblesFramesFromOneByteReads) {
  FalconStreamDecoder d;
  std::vector<FalconReport> want;
  for (int k = 0; k < 5; ++k) want.push_back(FalconReport{{static_cast<std::int16_t>(100 * k), -7, 300}, 1, 0});
  std::vector<FalconReport> got;
  for (const FalconReport& r : want) {
    const FalconPacket p = EncodeReport(r);
    for (std::uint8_t b : p) {
      d.Feed(std::span<const std::uint8_t>(&b, 1));
      for (const auto& e : Drain(d)) {
        ASSERT_EQ(e.kind, FalconStreamEvent::Kind::kReport);
        got.push_back(e.report);
      }
    }
  }
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].encoders, want[i].encoders);
  EXPECT_EQ(d.bad_frames(), 0u);
  EXPECT_EQ(d.skipped_bytes(), 0u);
}

TEST(FalconStreamDecoder, RandomSplitsGiveTheSameFrames) {
  std::mt19937 rng(3);
  std::vector<std::uint8_t> stream;
  for (int k = 0; k < 200; ++k) {
    const FalconPacket p = EncodeReport(FalconReport{{static_cast<std::int16_t>(k), static_cast<std::int16_t>(-k), 9}, 2, 7});
    stream.insert(stream.end(), p.begin(), p.end());
  }
  FalconStreamDecoder d;
  std::size_t pos = 0, frames = 0;
  std::uniform_int_distribution<std::size_t> len(0, 40);
  while (pos < stream.size()) {
    const std::size_t n = std::min(len(rng), stream.size() - pos);
    d.Feed(std::span<const std::uint8_t>(stream.data() + pos, n));
    pos += n;
    for (const auto& e : Drain(d)) {
      ASSERT_EQ(e.kind, FalconStreamEvent::Kind::kReport);
      EXPECT_EQ(e.report.encoders[0], static_cast<std::int16_t>(frames));
      EXPECT_EQ(e.offset, frames * 16);
      ++frames;
    }
  }
  EXPECT_EQ(frames, 200u);
}

TEST(FalconStreamDecoder, ResynchronisesAfterMisalignment) {
  const FalconPacket a = EncodeReport(FalconReport{{1, 2, 3}, 0, 0});
  const FalconPacket b = EncodeReport(FalconReport{{4, 5, 6}, 0, 0});
  std::vector<std::uint8_t> stream;
  stream.insert(stream.end(), a.begin() + 7, a.end());  // the tail of a frame (reading started late)
  stream.insert(stream.end(), b.begin(), b.begin() + 9);  // a frame cut short
  stream.insert(stream.end(), a.begin(), a.end());        // then good frames
  stream.insert(stream.end(), b.begin(), b.end());
  FalconStreamDecoder d;
  d.Feed(stream);
  const auto events = Drain(d);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].kind, FalconStreamEvent::Kind::kSkipped);
  EXPECT_EQ(events[0].bytes, 9u);
  EXPECT_EQ(events[1].kind, FalconStreamEvent::Kind::kBadFrame);
  EXPECT_EQ(events[1].check.byte_index, 9);  // the next '<' arrived inside the cut frame
  EXPECT_EQ(events[1].bytes, 9u);
  EXPECT_EQ(events[2].kind, FalconStreamEvent::Kind::kReport);
  EXPECT_EQ(events[2].report.encoders[0], 1);
  EXPECT_EQ(events[3].report.encoders[0], 4);
  EXPECT_EQ(d.reports(), 2u);
  EXPECT_EQ(d.bad_frames(), 1u);
}

TEST(FalconStreamDecoder, RejectsABadByteWithoutWaitingForTheWholeFrame) {
  FalconStreamDecoder d;
  const auto bytes = Bytes("<AAz");
  d.Feed(bytes);
  FalconStreamEvent e;
  ASSERT_TRUE(d.Next(&e));
  EXPECT_EQ(e.kind, FalconStreamEvent::Kind::kBadFrame);
  EXPECT_EQ(e.check.byte_index, 3);
  EXPECT_FALSE(d.Next(&e));
  EXPECT_EQ(d.buffered(), 0u);
}

TEST(FalconStreamDecoder, CorruptedByteInsideAFrameCostsOnlyThatFrame) {
  std::vector<std::uint8_t> stream;
  for (int k = 0; k < 10; ++k) {
    FalconPacket p = EncodeReport(FalconReport{{static_cast<std::int16_t>(k), 0, 0}, 0, 0});
    if (k == 4) p[6] = 0x00;
    stream.insert(stream.end(), p.begin(), p.end());
  }
  FalconStreamDecoder d;
  d.Feed(stream);
  std::vector<int> seen;
  for (const auto& e : Drain(d)) {
    if (e.kind == FalconStreamEvent::Kind::kReport) seen.push_back(e.report.encoders[0]);
  }
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 5, 6, 7, 8, 9}));
  EXPECT_EQ(d.bad_frames(), 1u);
}

TEST(FalconStreamDecoder, StripsModemStatusFromEvery64BytePacket) {
  // 8 frames = 128 payload bytes, sent as USB packets of 2 status + 62 payload bytes
  std::vector<std::uint8_t> payload;
  for (int k = 0; k < 8; ++k) {
    const FalconPacket p = EncodeReport(FalconReport{{static_cast<std::int16_t>(k), 1, 2}, 3, 0});
    payload.insert(payload.end(), p.begin(), p.end());
  }
  std::vector<std::uint8_t> usb;
  for (std::size_t pos = 0; pos < payload.size(); pos += 62) {
    usb.push_back(0x31);  // FTDI modem status
    usb.push_back(0x60);  // FTDI line status
    for (std::size_t i = pos; i < pos + 62 && i < payload.size(); ++i) usb.push_back(payload[i]);
  }
  ASSERT_EQ(usb.size(), 134u);  // 64 + 64 + 6

  std::vector<std::uint8_t> stripped(usb.size());
  EXPECT_EQ(StripFtdiModemStatus(usb, stripped), payload.size());

  // fed as one 134-byte read and as three separate 64/64/6-byte reads: same frames
  for (bool split : {false, true}) {
    FalconStreamDecoder d;
    if (split) {
      for (std::size_t pos = 0; pos < usb.size(); pos += 64) {
        d.FeedUsbRead(std::span<const std::uint8_t>(usb.data() + pos, std::min<std::size_t>(64, usb.size() - pos)));
      }
    } else {
      d.FeedUsbRead(usb);
    }
    int k = 0;
    for (const auto& e : Drain(d)) {
      ASSERT_EQ(e.kind, FalconStreamEvent::Kind::kReport);
      EXPECT_EQ(e.report.encoders[0], k++);
    }
    EXPECT_EQ(k, 8);
  }
}

TEST(FalconStreamDecoder, StatusOnlyReadsAddNothing) {
  FalconStreamDecoder d;
  const std::uint8_t status[2] = {0x31, 0x60};
  d.FeedUsbRead(status);
  FalconStreamEvent e;
  EXPECT_FALSE(d.Next(&e));
  EXPECT_EQ(d.buffered(), 0u);
}

TEST(FalconStreamDecoder, SurvivesFloodsOfGarbage) {
  FalconStreamDecoder d;
  std::mt19937 rng(5);
  std::vector<std::uint8_t> junk(5000);
  for (auto& b : junk) b = static_cast<std::uint8_t>(rng() & 0xff);
  d.Feed(junk);  // larger than the buffer, never drained in between
  Drain(d);
  const FalconPacket p = EncodeReport(FalconReport{{42, 0, 0}, 0, 0});
  // one stray '<' may sit at the end of the junk: a fresh frame after it must still decode
  d.Feed(p);
  d.Feed(p);
  int reports = 0;
  for (const auto& e : Drain(d)) {
    if (e.kind == FalconStreamEvent::Kind::kReport) {
      EXPECT_EQ(e.report.encoders[0], 42);
      ++reports;
    }
  }
  EXPECT_GE(reports, 1);
}

}  // namespace
}  // namespace hst::dev
