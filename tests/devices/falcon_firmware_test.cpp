// FTDI set-up and firmware upload against a scripted transport: the exact control transfers,
// the boot-loader handshakes, block echo checks, retries with close/reopen, timeouts, and a
// device that disappears half-way.
#include "devices/falcon_firmware.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "devices/falcon_packet.h"
#include "devices/ftdi_setup.h"
#include "tests/devices/scripted_usb_transport.h"

namespace hst::dev {
namespace {

using testing::ScriptedUsbTransport;

std::vector<std::uint8_t> Image(std::size_t n) {
  std::vector<std::uint8_t> image(n);
  for (std::size_t i = 0; i < n; ++i) image[i] = static_cast<std::uint8_t>((i * 37 + 11) & 0xff);
  return image;
}

std::vector<std::uint8_t> Slice(const std::vector<std::uint8_t>& v, std::size_t from, std::size_t n) {
  return {v.begin() + static_cast<long>(from), v.begin() + static_cast<long>(from + n)};
}

std::vector<std::uint8_t> Report() {
  const FalconPacket p = EncodeReport(FalconReport{});
  return {p.begin(), p.end()};
}

// steps 1..4 of an attempt, the handshake answered at once (Linux form)
void ScriptHandshakes(ScriptedUsbTransport& s) {
  s.ExpectSequence(FtdiFirmwareModeSequence());
  s.ExpectWrite({0x0a, 0x43, 0x0d}).ExpectRead({0x0a, 0x44, 0x2c, 0x0d});
  s.ExpectSequence(FtdiBootLoaderBaudSequence());
  s.ExpectWrite({0x41}).ExpectRead({0x41});
}

// step 5 with each echo split in two reads, then normal mode and a probe that answers
void ScriptBlocksAndProbe(ScriptedUsbTransport& s, const std::vector<std::uint8_t>& image) {
  for (std::size_t start = 0; start < image.size(); start += 62) {
    const std::size_t len = std::min<std::size_t>(62, image.size() - start);
    s.ExpectWrite(Slice(image, start, len));
    const std::size_t half = len / 2;
    s.ExpectRead(Slice(image, start, half));
    s.ExpectRead({});  // a status-only read in between is normal
    s.ExpectRead(Slice(image, start + half, len - half));
  }
  s.ExpectSequence(FtdiNormalModeSequence());
  s.ExpectWriteAny(16).ExpectRead(Report());
}

void ExpectScriptDone(const ScriptedUsbTransport& s) {
  for (const auto& f : s.failures()) ADD_FAILURE() << f;
  EXPECT_EQ(s.remaining(), 0u) << "script not fully used";
}

TEST(FtdiSetup, SequencesCarryTheDocumentedRequests) {
  const auto fw = FtdiFirmwareModeSequence();
  ASSERT_EQ(fw.size(), 9u);
  EXPECT_EQ(fw[0].request, kFtdiReset);
  EXPECT_EQ(fw[0].value, 1);
  EXPECT_EQ(fw[1].value, 2);
  EXPECT_EQ(fw[2].request, kFtdiSetLatencyTimer);
  EXPECT_EQ(fw[2].value, 16);
  EXPECT_EQ(fw[3].request, kFtdiSetBaudRate);
  EXPECT_EQ(fw[3].value, 0x4138);  // 9600 baud
  EXPECT_EQ(fw[4].request, kFtdiSetData);
  EXPECT_EQ(fw[4].value, 8);       // 8N1
  EXPECT_EQ(fw[5].request, kFtdiSetFlowCtrl);
  EXPECT_EQ(fw[6].value, 0x0200);  // RTS low
  EXPECT_EQ(fw[7].value, 0x0100);  // DTR low
  EXPECT_EQ(fw[8].value, 0x0101);  // DTR high
  const auto boot = FtdiBootLoaderBaudSequence();
  ASSERT_EQ(boot.size(), 2u);
  EXPECT_EQ(boot[0].value, 0x0100);
  EXPECT_EQ(boot[1].value, 0x15);
  const auto normal = FtdiNormalModeSequence();
  ASSERT_EQ(normal.size(), 4u);
  EXPECT_EQ(normal[0].request, kFtdiSetLatencyTimer);
  EXPECT_EQ(normal[0].value, 1);
  EXPECT_EQ(normal[1].value, 0x2);
  for (const auto* seq : {&fw, &boot, &normal}) {
    for (const auto& t : *seq) EXPECT_EQ(t.request_type, 0x40);
  }
}

TEST(FtdiSetup, AFailedControlTransferNamesTheStep) {
  ScriptedUsbTransport s;
  s.ExpectControl(kFtdiSetLatencyTimer, 1).ExpectControl(kFtdiSetBaudRate, 2, kUsbErrorPipe);
  std::string error;
  EXPECT_EQ(RunFtdiSequence(s, FtdiNormalModeSequence(), 1000, &error), kUsbErrorPipe);
  EXPECT_NE(error.find("set normal baud"), std::string::npos) << error;
  EXPECT_NE(error.find("LIBUSB_ERROR_PIPE"), std::string::npos) << error;
  ExpectScriptDone(s);
}

TEST(FalconFirmware, UploadsInEchoCheckedBlocks) {
  const auto image = Image(130);  // 62 + 62 + 6
  ScriptedUsbTransport s;
  s.ExpectOpen(0);
  ASSERT_EQ(s.Open(0), kUsbOk);
  ScriptHandshakes(s);
  ScriptBlocksAndProbe(s, image);
  std::vector<std::string> log;
  const FirmwareUploadResult r = UploadFalconFirmware(s, 0, image, {}, [&](const std::string& l) { log.push_back(l); });
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.attempts, 1);
  EXPECT_EQ(r.bytes_uploaded, 130u);
  EXPECT_FALSE(log.empty());
  ExpectScriptDone(s);
}

TEST(FalconFirmware, AcceptsTheHandshakeReplyWithItsLeadingZero) {
  ScriptedUsbTransport s;
  s.ExpectSequence(FtdiFirmwareModeSequence());
  s.ExpectWrite({0x0a, 0x43, 0x0d}).ExpectRead({0x00, 0x0a}).ExpectRead({0x44, 0x2c, 0x0d});  // split, macOS form
  s.ExpectSequence(FtdiBootLoaderBaudSequence());
  s.ExpectWrite({0x41}).ExpectRead({}).ExpectRead({0x41});
  const auto image = Image(10);
  s.ExpectWrite(image).ExpectRead(image);
  s.ExpectSequence(FtdiNormalModeSequence());
  std::size_t bytes = 0;
  int status = 0;
  std::string error;
  EXPECT_TRUE(UploadFalconFirmwareOnce(s, image, {}, &bytes, &status, &error)) << error;
  ExpectScriptDone(s);
}

TEST(FalconFirmware, RepeatsTheHandshakeUntilTheBootLoaderAnswersIncludingTimeouts) {
  ScriptedUsbTransport s;
  s.ExpectSequence(FtdiFirmwareModeSequence());
  s.ExpectWrite({0x0a, 0x43, 0x0d}).ExpectRead({});                          // silent
  s.ExpectWrite({0x0a, 0x43, 0x0d}).ExpectReadStatus(kUsbErrorTimeout);      // timed out
  s.ExpectWrite({0x0a, 0x43, 0x0d}).ExpectRead({0x0a, 0x44});                // a stray half answer ...
  s.ExpectRead({});                                                          // ... that never completes
  s.ExpectWrite({0x0a, 0x43, 0x0d}).ExpectRead({0x0a, 0x44, 0x2c, 0x0d});    // answered
  s.ExpectSequence(FtdiBootLoaderBaudSequence());
  s.ExpectWrite({0x41}).ExpectRead({0x41});
  const auto image = Image(5);
  s.ExpectWrite(image).ExpectRead(image);
  s.ExpectSequence(FtdiNormalModeSequence());
  std::size_t bytes = 0;
  int status = 0;
  std::string error;
  EXPECT_TRUE(UploadFalconFirmwareOnce(s, image, {}, &bytes, &status, &error)) << error;
  ExpectScriptDone(s);
}

TEST(FalconFirmware, EchoMismatchFailsTheAttemptAndTheRetryReopens) {
  const auto image = Image(70);
  ScriptedUsbTransport s;
  s.ExpectOpen(2);
  ASSERT_EQ(s.Open(2), kUsbOk);
  // attempt 1: the second block comes back with one byte changed
  ScriptHandshakes(s);
  s.ExpectWrite(Slice(image, 0, 62)).ExpectRead(Slice(image, 0, 62));
  auto corrupted = Slice(image, 62, 8);
  corrupted[3] ^= 0x10;
  s.ExpectWrite(Slice(image, 62, 8)).ExpectRead(corrupted);
  // attempt 2 after close/reopen
  s.ExpectClose().ExpectOpen(2);
  ScriptHandshakes(s);
  ScriptBlocksAndProbe(s, image);
  const FirmwareUploadResult r = UploadFalconFirmware(s, 2, image);
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.attempts, 2);
  ASSERT_EQ(r.attempt_errors.size(), 1u);
  EXPECT_NE(r.attempt_errors[0].find("echo mismatch at firmware byte 65"), std::string::npos) << r.attempt_errors[0];
  ExpectScriptDone(s);
}

TEST(FalconFirmware, MissingAutobaudEchoIsReported) {
  ScriptedUsbTransport s;
  s.ExpectSequence(FtdiFirmwareModeSequence());
  s.ExpectWrite({0x0a, 0x43, 0x0d}).ExpectRead({0x0a, 0x44, 0x2c, 0x0d});
  s.ExpectSequence(FtdiBootLoaderBaudSequence());
  s.ExpectWrite({0x41}).ExpectRead({0x40});
  std::size_t bytes = 0;
  int status = 0;
  std::string error;
  EXPECT_FALSE(UploadFalconFirmwareOnce(s, Image(4), {}, &bytes, &status, &error));
  EXPECT_NE(error.find("autobaud"), std::string::npos) << error;
  EXPECT_NE(error.find("40"), std::string::npos) << error;
  ExpectScriptDone(s);
}

TEST(FalconFirmware, ADeviceThatDisappearsHalfWayStopsTheRetries) {
  const auto image = Image(200);
  ScriptedUsbTransport s;
  s.ExpectOpen(0);
  ASSERT_EQ(s.Open(0), kUsbOk);
  ScriptHandshakes(s);
  s.ExpectWrite(Slice(image, 0, 62)).ExpectRead(Slice(image, 0, 62));
  s.ExpectWrite(Slice(image, 62, 62)).ExpectRead(Slice(image, 62, 20));
  s.ExpectReadStatus(kUsbErrorNoDevice);  // unplugged mid-echo
  const FirmwareUploadResult r = UploadFalconFirmware(s, 0, image);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.device_lost);
  EXPECT_EQ(r.attempts, 1);
  EXPECT_EQ(r.usb_status, kUsbErrorNoDevice);
  EXPECT_EQ(r.bytes_uploaded, 82u);
  EXPECT_NE(r.error.find("disappeared"), std::string::npos) << r.error;
  ExpectScriptDone(s);
}

TEST(FalconFirmware, ReopenThatFindsNoDeviceStops) {
  ScriptedUsbTransport s;
  s.ExpectOpen(0);
  ASSERT_EQ(s.Open(0), kUsbOk);
  s.ExpectSequence(FtdiFirmwareModeSequence());
  s.ExpectWrite({0x0a, 0x43, 0x0d}).ExpectRead({});
  s.ExpectClose().ExpectOpen(0, kUsbErrorNotFound);
  FirmwareUploadOptions o;
  o.handshake_tries = 1;
  const FirmwareUploadResult r = UploadFalconFirmware(s, 0, Image(8), o);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.device_lost);
  EXPECT_EQ(r.attempts, 2);
  ExpectScriptDone(s);
}

TEST(FalconFirmware, GivesUpAfterTheConfiguredAttemptsWithTheReason) {
  ScriptedUsbTransport s;
  s.ExpectOpen(0);
  ASSERT_EQ(s.Open(0), kUsbOk);
  FirmwareUploadOptions o;
  o.attempts = 3;
  o.handshake_tries = 2;
  for (int a = 0; a < 3; ++a) {
    if (a > 0) s.ExpectClose().ExpectOpen(0);
    s.ExpectSequence(FtdiFirmwareModeSequence());
    for (int k = 0; k < 2; ++k) s.ExpectWrite({0x0a, 0x43, 0x0d}).ExpectRead({});
  }
  const FirmwareUploadResult r = UploadFalconFirmware(s, 0, Image(8), o);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.device_lost);
  EXPECT_EQ(r.attempts, 3);
  EXPECT_EQ(r.attempt_errors.size(), 3u);
  EXPECT_NE(r.error.find("after 3 attempts"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("did not answer 0a 43 0d"), std::string::npos) << r.error;
  ExpectScriptDone(s);
}

TEST(FalconFirmware, AnUploadWhoseFirmwareStaysSilentIsRetried) {
  const auto image = Image(20);
  ScriptedUsbTransport s;
  s.ExpectOpen(0);
  ASSERT_EQ(s.Open(0), kUsbOk);
  ScriptHandshakes(s);
  s.ExpectWrite(image).ExpectRead(image);
  s.ExpectSequence(FtdiNormalModeSequence());
  for (int k = 0; k < 20; ++k) {  // the probe: 20 exchanges of 4 silent reads each
    s.ExpectWriteAny(16);
    for (int r = 0; r < 4; ++r) s.ExpectRead({});
  }
  s.ExpectClose().ExpectOpen(0);
  ScriptHandshakes(s);
  ScriptBlocksAndProbe(s, image);
  const FirmwareUploadResult r = UploadFalconFirmware(s, 0, image);
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.attempts, 2);
  ExpectScriptDone(s);
}

TEST(FalconFirmware, ProbeSeesRunningFirmwareAndSilence) {
  {
    ScriptedUsbTransport s;
    s.ExpectWriteAny(16).ExpectRead({}).ExpectRead(Report());
    const FirmwareProbeResult p = ProbeFalconFirmware(s);
    EXPECT_TRUE(p.running);
    ExpectScriptDone(s);
    // the probe sends a zero-force packet with homing mode on
    ASSERT_EQ(s.written().size(), 1u);
    FalconCommand c;
    ASSERT_TRUE(DecodeCommand(s.written()[0], &c).ok());
    EXPECT_EQ(c.motor, (std::array<std::int16_t, 3>{0, 0, 0}));
  }
  {
    ScriptedUsbTransport s;
    s.ExpectWriteAny(16).ExpectReadStatus(kUsbErrorNoDevice);
    const FirmwareProbeResult p = ProbeFalconFirmware(s);
    EXPECT_FALSE(p.running);
    EXPECT_EQ(p.usb_status, kUsbErrorNoDevice);
    ExpectScriptDone(s);
  }
}

TEST(FalconFirmware, FirmwareFileErrorsNameTheFile) {
  std::vector<std::uint8_t> image;
  std::string error;
  EXPECT_FALSE(ReadFirmwareFile("/nonexistent/nvent_firmware.bin", &image, &error));
  EXPECT_NE(error.find("/nonexistent/nvent_firmware.bin"), std::string::npos) << error;

  const auto dir = std::filesystem::temp_directory_path() / "hst_fw_test";
  std::filesystem::create_directories(dir);
  const auto empty = (dir / "empty.bin").string();
  std::ofstream(empty).close();
  EXPECT_FALSE(ReadFirmwareFile(empty, &image, &error));
  EXPECT_NE(error.find("empty"), std::string::npos) << error;

  const auto huge = (dir / "huge.bin").string();
  {
    std::ofstream out(huge, std::ios::binary);
    const std::vector<char> block(1024 * 1024, 'x');
    out.write(block.data(), static_cast<long>(block.size()));
  }
  EXPECT_FALSE(ReadFirmwareFile(huge, &image, &error));
  EXPECT_NE(error.find("right file"), std::string::npos) << error;

  const auto good = (dir / "fw.bin").string();
  {
    std::ofstream out(good, std::ios::binary);
    out << "\x01\x02\x03";
  }
  EXPECT_TRUE(ReadFirmwareFile(good, &image, &error)) << error;
  EXPECT_EQ(image, (std::vector<std::uint8_t>{1, 2, 3}));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hst::dev
